#include "sh/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/run_control.hpp"
#include "core/version.hpp"
#include "io/checkpoint.hpp"
#include "io/series.hpp"
#include "io/signals.hpp"
#include "pattern/pattern.hpp"
#include "sh/diagnostics.hpp"
#include "sh/parameters.hpp"
#include "sh/solver.hpp"

namespace sh {

void mean_and_sem(const std::vector<double>& x, double& mean, double& sem) {
  const std::size_t n = x.size();
  mean = 0;
  sem = 0;
  if (n == 0) return;
  for (double v : x) mean += v;
  mean /= double(n);
  if (n < 2) return;
  double c0 = 0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  c0 /= double(n);
  if (!(c0 > 0)) return;
  double tau = 0.5;
  for (std::size_t lag = 1; lag < n / 2; ++lag) {
    double c = 0;
    for (std::size_t i = 0; i + lag < n; ++i) c += (x[i] - mean) * (x[i + lag] - mean);
    c /= double(n - lag) * c0;
    if (c <= 0) break;
    tau += c;
    if (double(lag) >= 5 * tau) break;
  }
  sem = std::sqrt(c0 * 2 * tau / double(n));
}

namespace {

// The local spectrum columns packed as [cols][ny][2] doubles (global order along the first axis).
std::vector<double> pack(const SlabFft& fft, const Complex* spec) {
  std::vector<double> out(std::size_t(fft.cols()) * fft.ny() * 2);
  for (int ml = 0; ml < fft.cols(); ++ml)
    for (int n = 0; n < fft.ny(); ++n) {
      const Complex c = spec[std::size_t(ml) * fft.spec_stride() + n];
      out[(std::size_t(ml) * fft.ny() + n) * 2] = c.real();
      out[(std::size_t(ml) * fft.ny() + n) * 2 + 1] = c.imag();
    }
  return out;
}

void unpack(const SlabFft& fft, const std::vector<double>& in, Complex* spec) {
  if (in.size() != std::size_t(fft.cols()) * fft.ny() * 2) throw core::Error("checkpoint spectrum has the wrong size");
  for (int ml = 0; ml < fft.cols(); ++ml)
    for (int n = 0; n < fft.ny(); ++n)
      spec[std::size_t(ml) * fft.spec_stride() + n] =
          Complex(in[(std::size_t(ml) * fft.ny() + n) * 2], in[(std::size_t(ml) * fft.ny() + n) * 2 + 1]);
}

}  // namespace

RunResult run(MPI_Comm comm, const core::Config& cfg, const std::function<void(std::int64_t)>& after_step) {
  // Everything that can reject the configuration comes before anything is written.
  const RunSettings set = RunSettings::from_config(cfg);
  const core::RunControl rc = core::RunControl::from_config(cfg);
  const pattern::Options popt = pattern::options_from(cfg);
  pattern::validate(popt);
  const Grid& g = set.solver.grid;

  Solver solver(comm, set.solver);
  const Diagnostics diag(solver.fft(), g, popt);
  io::Checkpointer ckpt(comm, rc.checkpoint_dir(), "sh", rc.checkpoint_keep);
  const std::vector<std::uint64_t> spec_shape = {std::uint64_t(g.nxh()), std::uint64_t(g.ny), 2};

  std::vector<double> win_psi2, win_pmax;  // samples after the transient (the averaging window)
  std::optional<io::Series> series_box;
  if (!rc.restart.empty()) {
    const io::CheckpointInfo info = ckpt.resolve(rc.restart);
    io::H5File f = io::open_checkpoint(comm, info, "sh", cfg);
    const auto first = std::uint64_t(solver.fft().col_start());
    unpack(solver.fft(), f.read_rows<double>("/state/psi_hat", first, std::uint64_t(solver.fft().cols())),
           solver.spectrum());
    const bool prev = f.attr_int("/checkpoint", "have_prev") != 0;
    if (prev)
      unpack(solver.fft(), f.read_rows<double>("/state/nonlin_prev", first, std::uint64_t(solver.fft().cols())),
             solver.previous_nonlinear());
    solver.restore(info.counter, prev);
    if (f.attr_int("/checkpoint", "window") > 0) {
      win_psi2 = f.read_all<double>("/state/window_psi2");
      win_pmax = f.read_all<double>("/state/window_pmax");
    }
    // A restart that ends the transient later starts the averaging window afresh.
    if (core::restart_discards_window(info.counter, static_cast<long long>(win_psi2.size()), set.transient_steps,
                                      "sh_transient_steps"))
      win_psi2.clear(), win_pmax.clear();
    const auto samples = std::uint64_t(f.attr_int("/checkpoint", "samples"));
    f.close();
    series_box.emplace(io::Series::reopen(comm, rc.results_path(), samples, "sh", cfg));
    core::info(comm, "sh: restarted from %s at step %lld", info.path.c_str(), static_cast<long long>(info.counter));
  } else {
    core::create_output_dir(comm, rc.output);
    if (set.initial == Initial::stripes)
      solver.set_stripes(set.init_amplitude, set.init_mode);
    else
      solver.set_random(set.init_amplitude);
    series_box.emplace(io::Series::create(comm, rc.results_path(), "sh", cfg));
  }
  io::Series& series = *series_box;

  core::info(comm,
             "sh: %s, %d x %d points, box %.6g x %.6g (dx %.6g), eps %.6g, F %.6g, dt %.6g, %s%s, %lld + %lld "
             "steps, %d ranks",
             core::code_version(), g.nx, g.ny, g.lx, g.ly, g.dx(), set.solver.eps, set.solver.noise, set.solver.dt,
             scheme_name(set.solver.scheme).c_str(), set.solver.dealias ? " (2/3 de-aliased)" : "",
             static_cast<long long>(set.transient_steps), static_cast<long long>(set.average_steps),
             core::comm_size(comm));

  auto write_checkpoint = [&](std::int64_t step) {
    const auto info = ckpt.write(step, cfg, [&](io::H5File& f) {
      f.set_attr("/checkpoint", "time", solver.time());
      f.set_attr("/checkpoint", "samples", static_cast<long long>(series.samples()));
      f.set_attr("/checkpoint", "have_prev", static_cast<long long>(solver.has_previous_nonlinear() ? 1 : 0));
      f.set_attr("/checkpoint", "window", static_cast<long long>(win_psi2.size()));
      f.create_group("/state");
      const auto first = std::uint64_t(solver.fft().col_start());
      const auto psi = pack(solver.fft(), solver.spectrum());
      f.write_rows<double>("/state/psi_hat", psi, spec_shape, first);
      if (solver.has_previous_nonlinear()) {
        const auto nl = pack(solver.fft(), solver.previous_nonlinear());
        f.write_rows<double>("/state/nonlin_prev", nl, spec_shape, first);
      }
      if (!win_psi2.empty()) {
        f.write_all<double>("/state/window_psi2", win_psi2, {win_psi2.size()});
        f.write_all<double>("/state/window_pmax", win_pmax, {win_pmax.size()});
      }
    });
    core::info(comm, "sh: checkpoint %s", info.path.c_str());
  };
  std::int64_t last_field = -1;
  auto write_field = [&](std::int64_t step) {
    solver.to_real_space();
    const auto rows = solver.fft().local_rows();
    const std::string p =
        series.write_field("psi", std::uint64_t(step), rows, {std::uint64_t(g.ny), std::uint64_t(g.nx)},
                           std::uint64_t(solver.fft().row_start()));
    series.file().set_attr(p, "time", solver.time());
    series.file().set_attr(p, "step", static_cast<long long>(step));
    last_field = step;
  };

  const std::int64_t total = set.total_steps();
  const std::int64_t end = set.stop_at > 0 ? std::min(set.stop_at, total) : total;
  // Samples are measured every step of the averaging window and every sh_sample_every-th step; their
  // reductions are batched (one collective per `batch_max` samples, which matters at 42^2 where a
  // collective costs more than a step). flush() turns the pending samples into series rows and window
  // entries, in step order, before anything that depends on them is written (fields, checkpoints, end).
  const int batch_max = 64;
  std::vector<double> pending;
  std::vector<std::int64_t> pending_steps;
  auto record = [&](std::int64_t st, const Sample& smp) {
    if (st % set.sample_every == 0)
      series.append({{"step", double(st)},
                     {"time", double(st) * set.solver.dt},
                     {"psi2", smp.psi2},
                     {"pmax", smp.pmax},
                     {"mean", smp.mean},
                     {"wavelength", smp.wavelength},
                     {"wavelength_x", smp.wavelength_x},
                     {"k_peak", smp.k_peak},
                     {"pmax_bin", double(smp.pmax_bin)}});
    if (st > set.transient_steps) {
      win_psi2.push_back(smp.psi2);
      win_pmax.push_back(smp.pmax);
    }
  };
  auto flush = [&] {
    if (pending_steps.empty()) return;
    const std::vector<Sample> smp = diag.measure_batch(pending, int(pending_steps.size()));
    for (std::size_t k = 0; k < pending_steps.size(); ++k) record(pending_steps[k], smp[k]);
    pending.clear();
    pending_steps.clear();
  };
  io::SignalWatch watch;
  core::Progress progress(comm, "step", double(total), double(solver.step_index()), rc.progress_interval);
  const core::Stopwatch clock;
  const std::int64_t start_step = solver.step_index();
  bool stopped = false;
  while (solver.step_index() < end) {
    solver.step();
    const std::int64_t s = solver.step_index();
    if (after_step) after_step(s);
    if (s % set.sample_every == 0 || s > set.transient_steps) {
      if (diag.batchable()) {
        const std::vector<double> p = diag.partials(solver.spectrum());
        pending.insert(pending.end(), p.begin(), p.end());
        pending_steps.push_back(s);
        if (int(pending_steps.size()) >= batch_max) flush();
      } else {
        record(s, diag.measure(solver.spectrum()));  // annulus around the measured peak: one at a time
      }
    }
    if (set.field_every > 0 && s % set.field_every == 0) {
      flush();
      write_field(s);
    }
    // Signals are agreed on every signal_poll_every steps (one collective; a safe point).
    const io::SignalRequest req = (s % signal_poll_every == 0 || s == end) ? watch.poll(comm) : io::SignalRequest{};
    const bool at_stop = s == end && end < total;
    if (req.checkpoint || at_stop || (set.checkpoint_every > 0 && s % set.checkpoint_every == 0 && s < total)) {
      flush();
      write_checkpoint(s);
    }
    if (req.stop || at_stop) {
      stopped = true;
      core::info(comm, "sh: stopping at step %lld (%s); resume with -restart latest", static_cast<long long>(s),
                 req.stop ? "SIGTERM" : "-sh_stop_at");
      break;
    }
    progress.update(double(s), solver.time());
  }
  flush();

  RunResult res;
  res.step = solver.step_index();
  res.wall_seconds = clock.seconds();
  res.window_samples = std::int64_t(win_psi2.size());
  mean_and_sem(win_psi2, res.psi2_mean, res.psi2_sem);
  mean_and_sem(win_pmax, res.pmax_mean, res.pmax_sem);
  const double rate = res.wall_seconds > 0 ? double(res.step - start_step) / res.wall_seconds : 0;
  if (!stopped) {
    res.completed = true;
    if (last_field != res.step) write_field(res.step);
    write_checkpoint(res.step);  // lets a later run extend this one (-restart latest, more steps)
    char line[512];
    std::snprintf(line, sizeof line,
                  "sh eps=%.6g F=%.6g %dx%d dx=%.6g dt=%.6g %s: <psi^2> = %.6g +- %.2g, P_max = %.4f +- %.2g "
                  "(%lld steps averaged after %lld); %lld steps in %.3g s (%.3g steps/s, %d ranks)",
                  set.solver.eps, set.solver.noise, g.nx, g.ny, g.dx(), set.solver.dt,
                  scheme_name(set.solver.scheme).c_str(), res.psi2_mean, res.psi2_sem, res.pmax_mean, res.pmax_sem,
                  static_cast<long long>(res.window_samples), static_cast<long long>(set.transient_steps),
                  static_cast<long long>(res.step - start_step), res.wall_seconds, rate, core::comm_size(comm));
    series.summary("psi2_mean", res.psi2_mean);
    series.summary("psi2_sem", res.psi2_sem);
    series.summary("pmax_mean", res.pmax_mean);
    series.summary("pmax_sem", res.pmax_sem);
    series.summary("samples", double(res.window_samples));
    series.summary("steps", double(res.step));
    series.summary("eps", set.solver.eps);
    series.summary("noise", set.solver.noise);
    series.summary("line", std::string(line));
    progress.finish(double(res.step), solver.time());
    core::info(comm, "%s", line);
  }
  series.close();
  return res;
}

}  // namespace sh
