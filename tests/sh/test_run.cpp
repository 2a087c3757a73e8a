// shaker-sh end to end (sh::run): restart = unbroken run bit for bit (also across rank counts),
// SIGTERM/SIGUSR1, 1 rank = 2 ranks for the whole results file, rejected options write nothing, and the
// spectral diagnostics against pattern::analyze() of the gathered field.
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/h5file.hpp"
#include "io/signals.hpp"
#include "pattern/pattern.hpp"
#include "sh/diagnostics.hpp"
#include "sh/parameters.hpp"
#include "sh/run.hpp"
#include "sh_test_util.hpp"
#include "support/mpi_test.hpp"

namespace fs = std::filesystem;

namespace {

core::Config config(const std::string& out) {
  core::Config c;
  for (const auto* t : sh::tables())
    for (const auto& s : t->specs()) c.add(core::parse_value(s, s.default_value, false));
  c.set("output", out);
  c.set("progress_interval", "1e9");
  c.set("sh_eps", "0.1");
  c.set("sh_transient_steps", "300");
  c.set("sh_average_steps", "200");
  c.set("sh_sample_every", "7");
  c.set("sh_field_every", "100");
  c.set("seed", "4");
  return c;
}

// Every series column, every field and every numeric summary value of two results files, bitwise.
// (The text summary line holds the wall time and the rank count, so it is left out.)
bool same_results(MPI_Comm comm, const std::string& a, const std::string& b, std::string& why) {
  io::H5File fa = io::H5File::open(comm, a, io::Mode::read), fb = io::H5File::open(comm, b, io::Mode::read);
  auto same_data = [&](const std::string& ds) {
    const auto x = fa.read_all<double>(ds), y = fb.read_all<double>(ds);
    if (x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0) return true;
    why = ds + " differs";
    return false;
  };
  if (fa.list("/series") != fb.list("/series")) return why = "series columns differ", false;
  for (const auto& c : fa.list("/series"))
    if (!same_data("/series/" + c)) return false;
  if (fa.list("/fields/psi") != fb.list("/fields/psi")) return why = "field lists differ", false;
  for (const auto& f : fa.list("/fields/psi"))
    if (!same_data("/fields/psi/" + f)) return false;
  for (const auto& name : fa.attr_names("/summary")) {
    if (name == "line") continue;
    if (fa.attr_double("/summary", name) != fb.attr_double("/summary", name)) return why = "summary " + name, false;
  }
  return !fa.list("/series").empty();
}

MPI_Comm self_comm() {
  MPI_Comm c;
  MPI_Comm_split(MPI_COMM_WORLD, testsupport::rank(), 0, &c);
  return c;
}

}  // namespace

TEST(ShRun, RestartEqualsUnbrokenRunBitForBit) {
  const std::string dir = testsupport::scratch_dir("sh_restart");
  for (const char* scheme : {"etd1", "etd2"}) {
    auto full = config(dir + "/full-" + scheme);
    full.set("sh_scheme", scheme);
    const auto r = sh::run(MPI_COMM_WORLD, full);
    EXPECT_TRUE(r.completed);
    EXPECT_EQ(r.window_samples, 200);

    auto first = config(dir + "/split-" + std::string(scheme));
    first.set("sh_scheme", scheme);
    first.set("sh_stop_at", "233");  // not a sample, field or checkpoint step
    const auto r1 = sh::run(MPI_COMM_WORLD, first);
    EXPECT_FALSE(r1.completed);
    EXPECT_EQ(r1.step, 233);
    auto second = first;
    second.set("sh_stop_at", "0");
    second.set("restart", "latest");
    const auto r2 = sh::run(MPI_COMM_WORLD, second);
    EXPECT_TRUE(r2.completed);
    std::string why;
    EXPECT_TRUE(same_results(MPI_COMM_WORLD, dir + "/full-" + scheme + "/results.h5",
                             dir + "/split-" + std::string(scheme) + "/results.h5", why))
        << scheme << ": " << why;
  }
}

TEST(ShRun, RestartWithALaterTransientAveragesOnlyTheNewWindow) {
  // Regression: extending a finished run by restarting it with a longer transient kept the samples of the
  // old averaging window, so the summary mixed both windows. 150 steps (100 + 50 averaged), then a
  // restart with the full run's 300 + 200: the same summary as the unbroken run, bit for bit (the series
  // rows differ: every step after the transient in force when it was written is a row).
  const std::string dir = testsupport::scratch_dir("sh_extend");
  const auto r = sh::run(MPI_COMM_WORLD, config(dir + "/full"));
  EXPECT_TRUE(r.completed);
  auto first = config(dir + "/extended");
  first.set("sh_transient_steps", "100");
  first.set("sh_average_steps", "50");
  EXPECT_EQ(sh::run(MPI_COMM_WORLD, first).window_samples, 50);
  auto second = config(dir + "/extended");
  second.set("restart", "latest");
  const auto r2 = sh::run(MPI_COMM_WORLD, second);
  EXPECT_EQ(r2.window_samples, 200);
  auto summary = [](const std::string& path) {
    io::H5File f = io::H5File::open(MPI_COMM_WORLD, path, io::Mode::read);
    std::vector<std::pair<std::string, double>> v;
    for (const auto& name : f.attr_names("/summary"))
      if (name != "line" && name != "wall_seconds" && name != "steps_per_second")
        v.emplace_back(name, f.attr_double("/summary", name));
    return v;
  };
  const auto want = summary(dir + "/full/results.h5");
  EXPECT_EQ(want, summary(dir + "/extended/results.h5"));
  // A transient ending inside the checkpoint's window would need samples it did not keep: an error
  // naming the option, and the results file untouched.
  auto bad = config(dir + "/extended");
  bad.set("restart", "latest");
  bad.set("sh_transient_steps", "450");
  bad.set("sh_average_steps", "100");
  try {
    sh::run(MPI_COMM_WORLD, bad);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("-sh_transient_steps"), std::string::npos) << e.what();
  }
  EXPECT_EQ(want, summary(dir + "/extended/results.h5"));
}

TEST(ShRun, RestartOnAnotherRankCountAndOneRankEqualsAll) {
  if (testsupport::size() < 2) GTEST_SKIP() << "needs 2 ranks";
  const std::string dir = testsupport::scratch_dir("sh_xrank");
  MPI_Comm self = self_comm();
  sh::run(MPI_COMM_WORLD, config(dir + "/world"));
  // The same run on rank 0 alone.
  if (testsupport::rank() == 0) sh::run(self, config(dir + "/self"));
  // First part on all ranks, the rest on rank 0 alone; and the other way round.
  auto a1 = config(dir + "/w2s");
  a1.set("sh_stop_at", "250");
  sh::run(MPI_COMM_WORLD, a1);
  auto a2 = a1;
  a2.set("sh_stop_at", "0");
  a2.set("restart", "latest");
  if (testsupport::rank() == 0) sh::run(self, a2);
  auto b1 = config(dir + "/s2w");
  b1.set("sh_stop_at", "120");
  if (testsupport::rank() == 0) sh::run(self, b1);
  auto b2 = b1;
  b2.set("sh_stop_at", "0");
  b2.set("restart", "latest");
  sh::run(MPI_COMM_WORLD, b2);
  bool ok = true;
  std::string why;
  if (testsupport::rank() == 0) {
    for (const char* other : {"/self", "/w2s", "/s2w"}) {
      const bool same = same_results(self, dir + "/world/results.h5", dir + other + "/results.h5", why);
      EXPECT_TRUE(same) << other << ": " << why;
      ok = ok && same;
    }
  }
  EXPECT_TRUE(testsupport::all_ranks(ok));
  MPI_Comm_free(&self);
}

TEST(ShRun, SigtermCheckpointsAndStopsSigusr1CheckpointsAndContinues) {
  const std::string dir = testsupport::scratch_dir("sh_signals");
  sh::run(MPI_COMM_WORLD, config(dir + "/full"));
  auto cfg = config(dir + "/sig");
  // SIGUSR1 at step 50 (checkpoint, go on), SIGTERM at step 123 (checkpoint, stop), acted on at the next
  // poll (every sh::signal_poll_every steps: 64 and 128). The hook raises it on the last rank only: the
  // poll must spread it to every rank.
  const auto r = sh::run(MPI_COMM_WORLD, cfg, [](std::int64_t s) {
    if (testsupport::rank() != testsupport::size() - 1) return;
    if (s == 50) io::SignalWatch::raise_for_test(SIGUSR1);
    if (s == 123) io::SignalWatch::raise_for_test(SIGTERM);
  });
  auto next_poll = [](int s) {
    return (s + sh::signal_poll_every - 1) / sh::signal_poll_every * sh::signal_poll_every;
  };
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.step, next_poll(123));
  char name[64];
  std::snprintf(name, sizeof name, "/sig/checkpoints/sh-%09d.h5", next_poll(50));
  EXPECT_TRUE(fs::exists(dir + name));
  std::snprintf(name, sizeof name, "/sig/checkpoints/sh-%09d.h5", next_poll(123));
  EXPECT_TRUE(fs::exists(dir + name));
  auto again = cfg;
  again.set("restart", "latest");
  EXPECT_TRUE(sh::run(MPI_COMM_WORLD, again).completed);
  std::string why;
  EXPECT_TRUE(same_results(MPI_COMM_WORLD, dir + "/full/results.h5", dir + "/sig/results.h5", why)) << why;
}

TEST(ShRun, RejectedOptionsWriteNothing) {
  const std::string dir = testsupport::scratch_dir("sh_reject");
  auto odd = config(dir + "/odd");
  odd.set("sh_nx", "41");
  EXPECT_THROW(sh::run(MPI_COMM_WORLD, odd), core::Error);
  auto late = config(dir + "/late");
  late.set("sh_stop_at", "100000");
  EXPECT_THROW(sh::run(MPI_COMM_WORLD, late), core::Error);
  auto cfg = config(dir + "/x");
  EXPECT_THROW(cfg.set("sh_dt", "-1"), core::Error);       // range checked when parsed
  EXPECT_THROW(cfg.set("sh_scheme", "rk4"), core::Error);  // not a choice
  EXPECT_THROW(cfg.set("pattern_angular_bins", "0"), core::Error);
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_FALSE(fs::exists(dir + "/odd"));
  EXPECT_FALSE(fs::exists(dir + "/late"));
}

TEST(ShDiagnostics, AgreeWithPatternAnalyzeOfTheGatheredField) {
  // A noisy field near onset (structure at all angles) and pure stripes (P_max = 1).
  for (int kind = 0; kind < 2; ++kind) {
    sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::two_wavelengths(), 0.05, 1.2e-2, 0.5, sh::Scheme::etd1, 8));
    if (kind == 0) {
      s.set_random(0.05);
      s.run(300);
    } else {
      s.set_stripes(0.3, 2);
    }
    const sh::Diagnostics diag(s.fft(), s.grid(), pattern::Options{});
    const sh::Sample got = diag.measure(s.spectrum());
    const auto field = s.gather_field(0);
    if (testsupport::rank() == 0) {
      pattern::Field2D f(42, 42, s.grid().lx, s.grid().ly);
      f.data = field;
      const pattern::Analysis want = pattern::analyze(f);
      EXPECT_NEAR(got.psi2, want.psi2, 1e-12 * want.psi2);
      EXPECT_NEAR(got.pmax, want.pmax, 1e-12);
      EXPECT_EQ(got.pmax_bin, want.pmax_bin);
      EXPECT_NEAR(got.mean, want.mean, 1e-14);
      EXPECT_NEAR(got.wavelength, want.wavelength, 1e-12 * want.wavelength);
      EXPECT_NEAR(got.wavelength_x, want.wavelength_x, 1e-12 * want.wavelength_x);
      for (int b = 0; b < 21; ++b) EXPECT_NEAR(got.angular[b], want.angular[b], 1e-12 * want.angular[b] + 1e-20);
      if (kind == 1) {
        EXPECT_NEAR(got.pmax, 1.0, 1e-12);
      }
    }
  }
}

TEST(ShRun, MeanAndSemOfCorrelatedSeries) {
  // AR(1) with rho = 0.9: tau_int = (1 + rho)/(2 (1 - rho)) = 9.5, so the sem is sqrt(19) times the
  // naive one. Estimated from 2e5 samples to ~10 % (the window estimator's own scatter).
  core::Philox rng(3, core::Stream::pattern_test);
  std::vector<double> x(200000);
  double v = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    v = 0.9 * v + std::sqrt(1 - 0.81) * rng.normals(0, i)[0];
    x[i] = v;
  }
  double mean = 0, sem = 0;
  sh::mean_and_sem(x, mean, sem);
  const double want = std::sqrt(19.0 / double(x.size()));
  EXPECT_NEAR(sem / want, 1.0, 0.15);
  EXPECT_LT(std::fabs(mean), 4 * want);
}
