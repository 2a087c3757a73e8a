#pragma once
// Rank-0 logging and progress lines for long runs: "cycle 12/500  t = 66.8  3.2 cycles/s  ETA 2m32s".
#include <mpi.h>

#include <chrono>
#include <string>

namespace core {

int comm_rank(MPI_Comm comm);
int comm_size(MPI_Comm comm);

// printf-style line on rank 0 of comm (stdout, flushed).
void info(MPI_Comm comm, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
// printf-style line on any rank, prefixed with the rank (stderr).
void warn_local(MPI_Comm comm, const char* fmt, ...) __attribute__((format(printf, 2, 3)));

std::string format_duration(double seconds);  // "2m32s", "1h05m", "0.8s"

class Stopwatch {
 public:
  Stopwatch() : m_start(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count(); }
  void restart() { m_start = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point m_start;
};

// Prints a progress line at most every `interval` seconds of wall time (and at the end).
// `unit` names what is counted ("cycle", "step"); rates and ETA are measured from construction.
class Progress {
 public:
  Progress(MPI_Comm comm, std::string unit, double total, double done_at_start = 0, double interval = 10.0);
  // done: units completed so far (e.g. cycles); sim_time: simulated time.
  void update(double done, double sim_time, const std::string& extra = "");
  void finish(double done, double sim_time, const std::string& extra = "");

 private:
  void print(double done, double sim_time, const std::string& extra);
  MPI_Comm m_comm;
  std::string m_unit;
  double m_total, m_start_done, m_interval;
  Stopwatch m_clock;
  double m_last_print = -1e300;
};

}  // namespace core
