// The continuum driver end to end (2 ranks): exact restart (6 cycles unbroken = 3 cycles + checkpoint +
// restart + 3 cycles, bit for bit in the state and in every series column), restart on another rank
// count (2 -> 1), and option validation (a bad or unknown option is an error naming it, and nothing is
// written).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "continuum/options.hpp"
#include "continuum/simulation.hpp"
#include "core/error.hpp"
#include "core/parameters.hpp"
#include "core/run_control.hpp"
#include "core/scene.hpp"
#include "io/h5file.hpp"
#include "md/run.hpp"
#include "support/mpi_test.hpp"

namespace {

using Opts = std::vector<std::pair<std::string, std::string>>;

// A small, quick scene: 8 x 6 box (4 x 3 columns), ceiling 20 sigma, dz = 1.
Opts base(const std::string& out) {
  return {{"-lx", "8"},
          {"-ly", "6"},
          {"-gamma", "2.2"},
          {"-cont_dz", "1"},
          {"-cont_height", "20"},
          {"-output", out},
          {"-progress_interval", "1000"},
          {"-cont_profiles", "true"},
          {"-cont_profile_phases", "4"},
          {"-cont_checkpoint_every", "3"}};
}

// The small scene for `cycles` transient cycles only, without profiles or checkpoints (series only).
Opts series_only(const std::string& out, const char* cycles) {
  Opts a = base(out);
  a.insert(a.end(), {{"-transient_cycles", cycles},
                     {"-average_cycles", "0"},
                     {"-cont_profiles", "false"},
                     {"-cont_checkpoint_every", "0"}});
  return a;
}

core::Config config_from(const Opts& opts) {
  for (const auto& [k, v] : opts) PetscOptionsSetValue(nullptr, k.c_str(), v.c_str());
  struct Clear {  // also when read_config throws
    const Opts& o;
    ~Clear() {
      for (const auto& [k, v] : o) PetscOptionsClearValue(nullptr, k.c_str());
    }
  } clear{opts};
  const core::ParamTable* tables[] = {&core::scene_table(), &core::run_table(), &continuum::options_table()};
  return core::read_config(PETSC_COMM_WORLD, tables);
}

continuum::RunSummary run(MPI_Comm comm, Opts opts) {
  const core::Config cfg = config_from(opts);
  continuum::Simulation sim(comm, cfg);
  return sim.run();
}

std::vector<double> read_state(MPI_Comm comm, const std::string& path) {
  io::H5File f = io::H5File::open(comm, path, io::Mode::read);
  const auto shape = f.shape("/state");
  std::uint64_t n = 1;
  for (auto s : shape) n *= s;
  return f.read_range<double>("/state", 0, n);
}

std::vector<double> read_column(MPI_Comm comm, const std::string& path, const std::string& col) {
  io::H5File f = io::H5File::open(comm, path, io::Mode::read);
  return f.read_all<double>("/series/" + col);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

}  // namespace

// On the small scene (20 planes: the lid, when below the ceiling, steps with the whole grid's TS), and on
// 80 planes (dz 0.5, ceiling 40), where the lid's planes step with a TS of their own (32 planes) and on 2
// ranks exchange their ghosts through the partial DMDA.
static void restart_equals_unbroken(const std::string& name, const Opts& grid) {
  const std::string dir = testsupport::scratch_dir(name);
  auto with_grid = [&](Opts o) {
    o.insert(o.end(), grid.begin(), grid.end());
    return o;
  };
  // Unbroken: 6 cycles (4 transient + 2 averaged).
  Opts a = with_grid(base(dir + "/unbroken"));
  a.push_back({"-transient_cycles", "4"});
  a.push_back({"-average_cycles", "2"});
  const auto sa = run(PETSC_COMM_WORLD, a);
  EXPECT_EQ(sa.cycles, 6);
  // Broken: 3 cycles, then a restart from the latest checkpoint that runs on to 6.
  Opts b = with_grid(base(dir + "/broken"));
  b.push_back({"-transient_cycles", "3"});
  b.push_back({"-average_cycles", "0"});
  run(PETSC_COMM_WORLD, b);
  b.pop_back();
  b.pop_back();
  b.push_back({"-transient_cycles", "4"});
  b.push_back({"-average_cycles", "2"});
  b.push_back({"-restart", "latest"});
  const auto sb = run(PETSC_COMM_WORLD, b);
  EXPECT_EQ(sb.steps, sa.steps);
  EXPECT_EQ(sb.psi2_mean, sa.psi2_mean);
  const auto ua = read_state(PETSC_COMM_WORLD, dir + "/unbroken/checkpoints/continuum-000000006.h5");
  const auto ub = read_state(PETSC_COMM_WORLD, dir + "/broken/checkpoints/continuum-000000006.h5");
  EXPECT_TRUE(same_bits(ua, ub)) << "final states differ";
  for (const char* col : {"cycle", "time", "psi2", "pmax", "mean", "steps", "dt_min", "mass_drift"})
    EXPECT_TRUE(same_bits(read_column(PETSC_COMM_WORLD, dir + "/unbroken/results.h5", col),
                          read_column(PETSC_COMM_WORLD, dir + "/broken/results.h5", col)))
        << col;

  // Restart on one rank from the 2-rank checkpoint of cycle 3: the same cycles 4..6 as the 2-rank run.
  if (testsupport::rank() == 0) {
    std::filesystem::create_directories(dir + "/one/checkpoints");
    std::filesystem::copy_file(dir + "/broken/checkpoints/continuum-000000003.h5",
                               dir + "/one/checkpoints/continuum-000000003.h5");
    std::filesystem::copy_file(dir + "/broken/results.h5", dir + "/one/results.h5");
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  Opts c = b;
  for (auto& [k, v] : c)
    if (k == "-output") v = dir + "/one";
  if (testsupport::rank() == 0) {
    const auto sc = run(PETSC_COMM_SELF, c);
    EXPECT_EQ(sc.steps, sa.steps);
  } else {
    config_from(c);  // the options database is per process: keep the ranks' option reads symmetric
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  const auto uc = read_state(PETSC_COMM_WORLD, dir + "/one/checkpoints/continuum-000000006.h5");
  EXPECT_TRUE(same_bits(ua, uc)) << "2-rank run and its 1-rank restart differ";
  // The diagnostics too: the totals and the floors' sums are exact (core::ExactSum), so the mass drift
  // and the floor's mass of cycles 4..6 on one rank are those of the 2-rank run to the bit.
  for (const char* col : {"psi2", "mean", "mass_drift", "floor_mass", "negative_cells"})
    EXPECT_TRUE(same_bits(read_column(PETSC_COMM_WORLD, dir + "/broken/results.h5", col),
                          read_column(PETSC_COMM_WORLD, dir + "/one/results.h5", col)))
        << col << ": the 1-rank restart's series differs from the 2-rank run's";
}

TEST(Run, RestartEqualsUnbrokenRunBitForBit) {
  restart_equals_unbroken("continuum_restart", {});
  restart_equals_unbroken("continuum_restart_lid", {{"-cont_dz", "0.5"}, {"-cont_height", "40"}});
}

TEST(Run, RestartWithALaterTransientAveragesOnlyTheNewWindow) {
  // Regression: extending a finished run by restarting it with a longer transient kept the old window's
  // averages and profile sums, so the summary mixed both windows. 2 + 1 cycles, then a restart with 4 + 2:
  // the summary averages the samples of cycles 5 and 6 only. (Not bit-identical to an unbroken 4 + 2 run:
  // the profile phases of averaged cycles are landing points of the step, so cycle 3 stepped differently.)
  const std::string dir = testsupport::scratch_dir("continuum_extend");
  Opts a = base(dir + "/run");
  a.push_back({"-transient_cycles", "2"});
  a.push_back({"-average_cycles", "1"});
  EXPECT_EQ(run(PETSC_COMM_WORLD, a).samples_averaged, 1);
  Opts b = base(dir + "/run");
  b.push_back({"-transient_cycles", "4"});
  b.push_back({"-average_cycles", "2"});
  b.push_back({"-restart", "latest"});
  const auto s = run(PETSC_COMM_WORLD, b);
  EXPECT_EQ(s.cycles, 6);
  EXPECT_EQ(s.samples_averaged, 2);
  const auto psi2 = read_column(PETSC_COMM_WORLD, dir + "/run/results.h5", "psi2");
  ASSERT_EQ(psi2.size(), 6u);
  // The driver's running sum over the window, in the same order: exact.
  EXPECT_EQ(s.psi2_mean, (0.0 + psi2[4] + psi2[5]) / 2.0);
  io::H5File f = io::H5File::open(PETSC_COMM_WORLD, dir + "/run/results.h5", io::Mode::read);
  EXPECT_EQ(f.attr_int("/profiles", "cycles"), 2);
}

TEST(Run, ConservativeFloorKeepsTheMassTheFloorAdds) {
  // The density floor adds mass in the near-vacuum atmosphere; with -cont_floor_conserve (default) it is
  // taken back from the layer at every cycle's end, so the mass stays the initial one to the integer mass
  // count's rounding (~7e-12 per cell: < 1e-10 here); without, the drift is the floor's mass.
  const std::string dir = testsupport::scratch_dir("continuum_floor");
  auto drift = [&](const char* on) {
    Opts a = base(dir + "/" + on);
    a.push_back({"-transient_cycles", "6"});
    a.push_back({"-average_cycles", "0"});
    a.push_back({"-fstar", "0.25"});
    a.push_back({"-cont_density_floor", "1e-6"});  // 1000x the default, so the floor's mass is well above the rounding
    a.push_back({"-cont_floor_conserve", on});
    run(PETSC_COMM_WORLD, a);
    const auto d = read_column(PETSC_COMM_WORLD, dir + "/" + on + "/results.h5", "mass_drift");
    const auto f = read_column(PETSC_COMM_WORLD, dir + "/" + on + "/results.h5", "floor_mass");
    double dmax = 0;
    for (double x : d) dmax = std::max(dmax, std::abs(x));
    return std::pair{dmax, f.back()};
  };
  const auto [d_on, f_on] = drift("true");
  const auto [d_off, f_off] = drift("false");
  EXPECT_GT(f_on, 1e-7) << "the floor must be active for this test to mean something";
  EXPECT_LT(d_on, 1e-10);
  EXPECT_NEAR(d_off, f_off, 1e-3 * f_off);  // without: the drift is what the floor added (to 0.1%)
}

TEST(Run, TheDensityFloorDoesNotBiasTheLayerHeight) {
  // The near-vacuum atmosphere sits at the density floor and counts in z_cm, ~75 sigma of it above the
  // layer under the 80 sigma ceiling. Its effect on the mean z_cm is proportional to n_floor (measured in
  // this scene, 4 cycles, against n_floor = 1e-12: 4.0e-6 sigma by cycle 4 at the default 1e-9; 4.0e-7,
  // 3.6e-8 at 1e-10, 1e-11; 6.4e-4 at the former default 1e-6, where it also set an error floor of
  // ~2e-5 sigma under every time-step study of the column, docs/continuum.md). The bound, 2e-5 sigma, is
  // 5x the default's measured bias and 32x below the former default's, which fails this test.
  const std::string dir = testsupport::scratch_dir("continuum_floor_bias");
  auto mean = [&](const char* sub, const char* floor) {
    Opts a = series_only(dir + "/" + sub, "4");
    a.push_back({"-cont_height", "80"});
    if (floor) a.push_back({"-cont_density_floor", floor});
    run(PETSC_COMM_WORLD, a);
    return read_column(PETSC_COMM_WORLD, dir + "/" + sub + "/results.h5", "mean");
  };
  const auto m_default = mean("default", nullptr), m_low = mean("low", "1e-12");
  ASSERT_EQ(m_default.size(), m_low.size());
  ASSERT_GE(m_default.size(), 4u);
  for (std::size_t i = 0; i < m_default.size(); ++i) EXPECT_NEAR(m_default[i], m_low[i], 2e-5) << "cycle " << i;
}

TEST(Run, ActiveHeightChangesTheLayerLessThanTheTimeScheme) {
  // The active height (default: a lid 4 sigma above the highest cell with n > 10 n_floor) against every
  // plane computed up to the 80 sigma ceiling, on the laterally uniform layer at Gamma = 2.2 (the
  // boundary-condition study's column, default dz = 0.25 and scheme SSP(9,3)). The lid rides ~13 sigma
  // above the plate and the planes computed are ~15 % of the column's; z_cm at phase 0 differs by at
  // most 6e-7 sigma over 30 cycles (measured). The bound, 5e-6 sigma, is below the default scheme's own
  // time error of this z_cm (7.7e-6 sigma, docs/continuum.md "Many-stage SSP schemes"), so the lid costs
  // no accuracy the scheme has; the mass stays the initial one (the lid is a wall: no flux through it).
  const std::string dir = testsupport::scratch_dir("continuum_lid");
  auto column = [&](const char* sub, const char* threshold) {
    const Opts a = {{"-lx", "10"},
                    {"-ly", "10"},
                    {"-gamma", "2.2"},
                    {"-cont_lateral", "uniform"},
                    {"-transient_cycles", "10"},
                    {"-average_cycles", "0"},
                    {"-cont_active_threshold", threshold},
                    {"-output", dir + "/" + sub},
                    {"-progress_interval", "1000"}};
    run(PETSC_COMM_WORLD, a);
    return dir + "/" + sub + "/results.h5";
  };
  const std::string whole = column("whole", "0"), lid = column("lid", "10");
  const auto m_whole = read_column(PETSC_COMM_WORLD, whole, "mean"), m_lid = read_column(PETSC_COMM_WORLD, lid, "mean");
  ASSERT_EQ(m_whole.size(), m_lid.size());
  ASSERT_GE(m_lid.size(), 10u);
  for (std::size_t i = 0; i < m_lid.size(); ++i) EXPECT_NEAR(m_lid[i], m_whole[i], 5e-6) << "cycle " << i;
  for (double d : read_column(PETSC_COMM_WORLD, lid, "mass_drift")) EXPECT_LT(std::abs(d), 1e-10);
  for (double h : read_column(PETSC_COMM_WORLD, lid, "lid")) {
    EXPECT_GT(h, 8.0);   // above the layer (z_cm ~4 sigma, top ~7 sigma) ...
    EXPECT_LT(h, 20.0);  // ... and far below the ceiling
  }
  for (double h : read_column(PETSC_COMM_WORLD, whole, "lid")) EXPECT_EQ(h, 80.0);
  io::H5File f = io::H5File::open(PETSC_COMM_WORLD, lid, io::Mode::read);
  EXPECT_LT(f.attr_double("/summary", "active_fraction"), 0.25);
}

TEST(Run, BadOptionsAreRejectedBeforeAnythingIsWritten) {
  const std::string dir = testsupport::scratch_dir("continuum_options");
  auto expect_error = [&](Opts extra, const std::string& name) {
    Opts o = base(dir + "/out");
    o.insert(o.end(), extra.begin(), extra.end());
    try {
      run(PETSC_COMM_WORLD, o);
      ADD_FAILURE() << "accepted " << name;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << name;
  };
  expect_error({{"-cont_dz", "-1"}}, "-cont_dz");
  expect_error({{"-cont_dz", "0.7"}}, "-cont_dz");                                   // does not divide the height
  expect_error({{"-cont_flux", "upwind"}}, "-cont_flux");                            // not a choice
  expect_error({{"-cont_dx", "5"}}, "-cont_dx");                                     // does not divide lx = 8
  expect_error({{"-cont_nu_max", "0.645"}}, "-cont_nu_max");                         // above nu_c = 0.64
  expect_error({{"-cont_scheme", "ssp3"}, {"-cont_stages", "8"}}, "-cont_stages");   // not a square
  expect_error({{"-cont_scheme", "euler"}, {"-cont_stages", "2"}}, "-cont_stages");  // one stage only
  expect_error({{"-cont_scheme", "ssp2"}, {"-cont_stages", "1"}}, "-cont_stages");
  expect_error({{"-cont_active_threshold", "0.5"}}, "-cont_active_threshold");  // the lid's density below the floor
  expect_error({{"-cont_active_margin", "-1"}}, "-cont_active_margin");
  expect_error({{"-cont_step_retries", "-1"}}, "-cont_step_retries");
  expect_error({{"-cont_step_retries", "2.5"}}, "-cont_step_retries");                 // not an integer
  expect_error({{"-cont_restitution_law", "bizon"}}, "-cont_restitution_law");         // not a choice
  expect_error({{"-cont_initial_state", dir + "/none.h5"}}, "-cont_initial_state");    // no such file
  expect_error({{"-cont_initial_state_noise", "0.01"}}, "-cont_initial_state_noise");  // no state to perturb
  expect_error({{"-cont_initial_state_noise", "0.5"}}, "-cont_initial_state_noise");   // a factor could reach 0
  expect_error({{"-cont_speed_max", "-1"}}, "-cont_speed_max");
  expect_error({{"-cont_initial_md_min_density", "0.2"}}, "-cont_initial_md_min_density");  // above the range
  expect_error({{"-cont_contact_pressure", "-1e-4"}}, "-cont_contact_pressure");
  expect_error({{"-cont_contact_upwind", "true"}}, "-cont_contact_upwind");  // no contact pressure
  expect_error({{"-cont_contact_pressure", "1e-4"}, {"-cont_contact_nu", "0.635"}}, "-cont_contact_nu");  // >= nu_max
  expect_error({{"-cont_contact_pressure", "1e-4"}, {"-cont_hydrostatic_reconstruction", "true"}},
               "-cont_contact_pressure");  // its face pressures leave p_c out
  expect_error({{"-cont_restitution_law", "bizon_thermal"}, {"-cont_hydrostatic_reconstruction", "true"}},
               "-cont_restitution_law");  // the hydrostatic faces assume the constant law
}

TEST(Run, InitialStateContinuesTheRunItWasTakenFrom) {
  // -cont_initial_state: a run started from the checkpoint of cycle 3 of another run (t = 0, cycle 0) goes on
  // as that run's cycles 4 to 6 did (2 cycles, then a restart to 3). Not to the bit: the plate's phase is computed from
  // t = 0 instead of t = 3 periods (sin(omega t) differs in the last bits) and the step sequence starts afresh (its
  // first step is not the one that followed the checkpoint). Measured here: z_cm differs by 6e-12, 1.6e-11 and 3e-12
  // sigma, the final states by 3.4e-12 relative; the bounds (1e-8 sigma, 1e-8) are ~1000x above that and far below what
  // a change of any option does (another Gamma moves z_cm by ~0.1 sigma). Also: a checkpoint of another box is refused,
  // naming the option and the mismatch, and nothing is written.
  const std::string dir = testsupport::scratch_dir("continuum_initial_state");
  Opts a = base(dir + "/a");
  a.push_back({"-transient_cycles", "6"});
  a.push_back({"-average_cycles", "0"});
  run(PETSC_COMM_WORLD, a);
  const std::string from = dir + "/a/checkpoints/continuum-000000003.h5";
  Opts b = base(dir + "/b");
  b.push_back({"-transient_cycles", "2"});
  b.push_back({"-average_cycles", "0"});
  b.push_back({"-cont_initial_state", from});
  b.push_back({"-cont_initial_noise", "0.3"});  // not used: the state comes from the file
  run(PETSC_COMM_WORLD, b);
  const auto za = read_column(PETSC_COMM_WORLD, dir + "/a/results.h5", "mean");
  const auto zb = read_column(PETSC_COMM_WORLD, dir + "/b/results.h5", "mean");
  ASSERT_EQ(za.size(), 6u);
  ASSERT_EQ(zb.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(zb[i], za[3 + i], 1e-8) << "cycle " << 4 + i;
  // The mass is the file's (the scene's 6 Lx Ly is not imposed): the drift series starts at zero.
  EXPECT_LT(std::abs(read_column(PETSC_COMM_WORLD, dir + "/b/results.h5", "mass_drift").back()), 1e-10);
  // A restart of such a run needs no -cont_initial_state (it is not read on restart) and goes on from the
  // run's own checkpoint: cycle 3 of b is a's cycle 6 to the same tolerance.
  Opts b2 = base(dir + "/b");
  b2.push_back({"-transient_cycles", "3"});
  b2.push_back({"-average_cycles", "0"});
  b2.push_back({"-cont_initial_noise", "0.3"});  // the run's own options, less -cont_initial_state
  b2.push_back({"-restart", "latest"});
  EXPECT_EQ(run(PETSC_COMM_WORLD, b2).cycles, 3);
  const auto zb2 = read_column(PETSC_COMM_WORLD, dir + "/b/results.h5", "mean");
  ASSERT_EQ(zb2.size(), 3u);
  EXPECT_NEAR(zb2[2], za[5], 1e-8);
  const auto ua = read_state(PETSC_COMM_WORLD, dir + "/a/checkpoints/continuum-000000006.h5");
  const auto ub = read_state(PETSC_COMM_WORLD, dir + "/b/checkpoints/continuum-000000003.h5");
  ASSERT_EQ(ua.size(), ub.size());
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ua.size(); ++i) {
    num = std::max(num, std::abs(ua[i] - ub[i]));
    den = std::max(den, std::abs(ua[i]));
  }
  EXPECT_LT(num / den, 1e-8);
  EXPECT_GT(num / den, 0.0) << "bit-identical: the test no longer checks what its comment says";

  // -cont_initial_state_noise perturbs the loaded columns: the flat layer of cycle 3 (its lateral structure
  // decays, <psi^2> 1.7e-12 sigma^2 at cycle 4) gets a 5 % column perturbation again, and one cycle later <psi^2>
  // is 8.3e-6 (measured; a 1 % perturbation of the slab gave 7.8e-7 at cycle 1 of run a): the bound, 1000x the
  // unperturbed value, fails if the option is ignored. The mass is the perturbed state's from the start.
  Opts d = base(dir + "/d");
  d.push_back({"-transient_cycles", "1"});
  d.push_back({"-average_cycles", "0"});
  d.push_back({"-cont_initial_state", from});
  d.push_back({"-cont_initial_state_noise", "0.05"});
  run(PETSC_COMM_WORLD, d);
  const auto pa = read_column(PETSC_COMM_WORLD, dir + "/a/results.h5", "psi2");
  const auto pd = read_column(PETSC_COMM_WORLD, dir + "/d/results.h5", "psi2");
  ASSERT_EQ(pd.size(), 1u);
  EXPECT_GT(pd[0], 1e3 * pa[3]) << pd[0] << " against " << pa[3];
  EXPECT_LT(std::abs(read_column(PETSC_COMM_WORLD, dir + "/d/results.h5", "mass_drift").back()), 1e-10);

  Opts c = base(dir + "/c");
  for (auto& [k, v] : c)
    if (k == "-lx") v = "12";
  c.push_back({"-cont_initial_state", from});
  try {
    run(PETSC_COMM_WORLD, c);
    ADD_FAILURE() << "accepted the checkpoint of another box";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("-cont_initial_state"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/c"));
}

TEST(Run, InitialMdStartsFromTheGrainsOfAnMdCheckpoint) {
  // -cont_initial_md: a run of 0 cycles from the MD checkpoint of cycle 2 of a small MD layer (8 x 6, 4 grains
  // per sigma^2: 192 grains, where this scene's slab would hold 6 per sigma^2, 288) writes its initial state
  // (the checkpoint of cycle 0). It holds the MD's grains: mass 192 plus the floor's (to rounding), and its
  // centre of mass above the plate is the MD's own `layer_height` of that instant (computed by the engine from
  // the grains, not by the deposit): without the vertical filter measured 2.2e-4 sigma apart at dz = 0.25 (the
  // deposit puts mass at cell centres: an error of order dz^2; the floor's share is 4e-8), bound 2e-3
  // (dz^2 / 32). A wrong frame (the plate at z = A = 1.7 sigma) or a grain not advanced to the checkpoint's
  // time would be off by far more.
  // Refused, naming the option, with nothing written: with -cont_initial_state as well, a checkpoint of another
  // box, a continuum checkpoint.
  const std::string dir = testsupport::scratch_dir("continuum_initial_md");
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {  // the MD runs on one rank
    core::Config c;
    for (const core::ParamTable* t : md::tables())
      for (const auto& s : t->specs()) c.add(core::parse_value(s, s.default_value, false));
    for (const auto& [k, v] : Opts{{"lx", "8"},
                                   {"ly", "6"},
                                   {"areal_density", "4"},
                                   {"transient_cycles", "3"},
                                   {"average_cycles", "0"},
                                   {"output", dir + "/md"},
                                   {"progress_interval", "1000"},
                                   {"md_checkpoint_every", "1"}})
      c.set(k, v);
    ASSERT_TRUE(md::run(MPI_COMM_SELF, c).completed);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  const std::string from = dir + "/md/checkpoints/md-000000002.h5";
  Opts a = base(dir + "/a");
  a.push_back({"-transient_cycles", "0"});
  a.push_back({"-average_cycles", "0"});
  a.push_back({"-cont_dz", "0.25"});
  a.push_back({"-cont_initial_md", from});
  a.push_back({"-cont_initial_md_smoothing", "0"});
  run(PETSC_COMM_WORLD, a);
  const auto u = read_state(PETSC_COMM_WORLD, dir + "/a/checkpoints/continuum-000000000.h5");
  ASSERT_EQ(u.size(), 80u * 3 * 4 * 5);
  double mass = 0, mz = 0;
  for (std::size_t c = 0; c < u.size() / 5; ++c) {
    mass += u[5 * c] * 2 * 2 * 0.25;  // cells of 2 x 2 x 0.25 sigma, natural order (k slowest)
    mz += u[5 * c] * 2 * 2 * 0.25 * ((double(c / 12) + 0.5) * 0.25);
  }
  EXPECT_NEAR(mass, 192 + 1e-9 * 8 * 6 * 20, 1e-10);
  io::H5File f = io::H5File::open(PETSC_COMM_WORLD, dir + "/md/results.h5", io::Mode::read);
  const auto h = f.read_all<double>("/series/layer_height");
  f.close();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_NEAR(mz / mass, h[1], 2e-3);
  // A laterally uniform run takes the grains of the whole plate into its one column: 4 per sigma^2.
  Opts col = base(dir + "/column");
  for (const auto& kv : Opts{{"-transient_cycles", "0"},
                             {"-average_cycles", "0"},
                             {"-cont_lateral", "uniform"},
                             {"-cont_dz", "0.25"},
                             {"-cont_initial_md", from}})
    col.push_back(kv);
  run(PETSC_COMM_WORLD, col);
  const auto uc = read_state(PETSC_COMM_WORLD, dir + "/column/checkpoints/continuum-000000000.h5");
  ASSERT_EQ(uc.size(), 80u * 5);
  double areal = 0;
  for (std::size_t c = 0; c < 80; ++c) areal += uc[5 * c] * 0.25;
  EXPECT_NEAR(areal, 4 + 1e-9 * 20, 1e-12);

  auto refused = [&](const std::string& sub, Opts extra) {
    Opts b = base(dir + "/" + sub);
    b.insert(b.end(), extra.begin(), extra.end());
    try {
      run(PETSC_COMM_WORLD, b);
      ADD_FAILURE() << "accepted " << sub;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find("-cont_initial_md"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + sub)) << sub;
  };
  refused("both", {{"-cont_initial_md", from}, {"-cont_initial_state", dir + "/a/checkpoints/continuum-000000001.h5"}});
  refused("other_box", {{"-cont_initial_md", from}, {"-lx", "12"}});
  refused("not_md", {{"-cont_initial_md", dir + "/a/checkpoints/continuum-000000001.h5"}});
}

TEST(Run, ManyStageSchemesTakeTheirLongerStepsAndAgree) {
  // -cont_stages: SSP(9,3) (SSP coefficient 6) at C = 4.8 and SSP(5,2) (coefficient 4) at C = 3.2 take
  // ~1/3 and ~1/4 of the steps of SSP(4,3) at C = 1.6 and SSP2 (Heun) at C = 0.8 on the driven
  // column at dz = 0.25, where the viscous limit sets ~90 % of the steps (the advective, viscous and
  // conductive limits scale with C; the cooling limit and the events do not), stay stable, and give the
  // same layer. Bounds on the mean z_cm per cycle against SSP(9,3), the most accurate of the four: in the
  // column work-precision study (docs/continuum.md, the same column under an 80 sigma ceiling, 20 cycles,
  // max over 32 phases) SSP(9,3) C = 4.8 is 7.7e-6 sigma off the converged z_cm, SSP(4,3) C = 1.6 3.8e-6,
  // SSP2 C = 0.8 7.9e-5 and SSP(4,2) C = 2.4 2.3e-4 (the error of SSP(s,2) at C = 0.8 (s - 1) grows with
  // s). Measured here: 5.6e-7, 3.8e-5 and 1.4e-4 sigma. Bounds 1e-5 for SSP(4,3), 1e-4 for SSP2 and 3e-4
  // for SSP(5,2): a scheme that went unstable or lost an order would be off by 1e-2 sigma or more.
  const std::string dir = testsupport::scratch_dir("continuum_stages");
  auto go = [&](const char* sub, const char* scheme, const char* stages, const char* cfl) {
    Opts a = series_only(dir + "/" + sub, "3");
    a.push_back({"-cont_lateral", "uniform"});
    a.push_back({"-cont_dz", "0.25"});
    a.push_back({"-cont_height", "40"});
    a.push_back({"-cont_scheme", scheme});
    a.push_back({"-cont_stages", stages});
    a.push_back({"-cont_cfl", cfl});
    const auto s = run(PETSC_COMM_WORLD, a);
    const auto m = read_column(PETSC_COMM_WORLD, dir + "/" + sub + "/results.h5", "mean");
    std::printf("  %s (%s stages) C = %s: %lld steps, mean z_cm %.8f %.8f %.8f\n", scheme, stages, cfl, s.steps, m[0],
                m[1], m[2]);
    return std::make_pair(m, s.steps);
  };
  const auto [m3, n3] = go("ssp3", "ssp3", "4", "1.6");
  const auto [m9, n9] = go("ssp93", "ssp3", "0", "0");  // the default: SSP(9,3), C = 0.8 x 6
  const auto [m2, n2] = go("ssp2", "ssp2", "0", "0");   // Heun, C = 0.8
  const auto [m5, n5] = go("ssp52", "ssp2", "5", "3.2");
  EXPECT_LT(double(n9), 0.5 * double(n3));
  EXPECT_LT(double(n5), 0.5 * double(n2));
  ASSERT_EQ(m3.size(), m9.size());
  ASSERT_EQ(m2.size(), m5.size());
  ASSERT_EQ(m2.size(), m3.size());
  for (std::size_t i = 0; i < m3.size(); ++i) {
    EXPECT_NEAR(m3[i], m9[i], 1e-5) << "cycle " << i;
    EXPECT_NEAR(m2[i], m9[i], 1e-4) << "cycle " << i;
    EXPECT_NEAR(m5[i], m9[i], 3e-4) << "cycle " << i;
  }
}
