#include "core/log.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace core {

int comm_rank(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int comm_size(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

void info(MPI_Comm comm, const char* fmt, ...) {
  if (comm_rank(comm) != 0) return;
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stdout, fmt, ap);
  va_end(ap);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

void warn_local(MPI_Comm comm, const char* fmt, ...) {
  std::fprintf(stderr, "[rank %d] ", comm_rank(comm));
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stderr, fmt, ap);
  va_end(ap);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

std::string format_duration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

Progress::Progress(MPI_Comm comm, std::string unit, double total, double done_at_start, double interval)
    : m_comm(comm), m_unit(std::move(unit)), m_total(total), m_start_done(done_at_start), m_interval(interval) {}

void Progress::update(double done, double sim_time, const std::string& extra) {
  const double now = m_clock.seconds();
  if (now - m_last_print < m_interval) return;
  m_last_print = now;
  print(done, sim_time, extra);
}

void Progress::finish(double done, double sim_time, const std::string& extra) {
  print(done, sim_time, extra);
}

void Progress::print(double done, double sim_time, const std::string& extra) {
  const double elapsed = m_clock.seconds();
  const double rate = elapsed > 0 ? (done - m_start_done) / elapsed : 0;
  const double eta = rate > 0 ? (m_total - done) / rate : INFINITY;
  info(m_comm, "%s %.0f/%.0f  t = %.6g  %.3g %ss/s  elapsed %s  ETA %s%s%s", m_unit.c_str(), done, m_total, sim_time,
       rate, m_unit.c_str(), format_duration(elapsed).c_str(), format_duration(eta).c_str(), extra.empty() ? "" : "  ",
       extra.c_str());
}

}  // namespace core
