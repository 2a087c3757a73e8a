// 1 rank = 2 ranks (architecture rule 2): the same run on the world communicator (2 ranks) and on
// each rank alone gives the same state in natural order. The RHS is evaluated per cell from its
// ghosted neighbourhood with a fixed operation order and the step size from a max-reduction (exact),
// so the match is bit for bit -- stricter than the required 1e-12 relative.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "continuum/initial_condition.hpp"
#include "core/rng.hpp"
#include "solver_fixtures.hpp"
#include "support/mpi_test.hpp"

using namespace cont_test;

namespace {

// A layer-like state: dense bottom, dilute top, random horizontal velocities keyed by global index; above
// `top` the near vacuum at the density floor of compare_world_and_self (1e-6), at rest.
void layer_state(continuum::Solver& s, double top) {
  const auto& st = s.settings();
  const core::Philox rng(3, core::Stream::pattern_test);
  s.set_state([&](int i, int j, int k, double* U) {
    const double z = (k + 0.5) * st.model.spacing[2];
    const auto r = rng.uniforms(std::uint64_t(i + st.cells[0] * (j + st.cells[1] * k)), 0);
    double n = 1e-3 + 0.9 * std::exp(-z / 2.0) * (1 + 0.05 * (r[0] - 0.5));
    double ux = 0.2 * (r[1] - 0.5), uy = 0.2 * (r[2] - 0.5), uz = 0.1 * (r[3] - 0.5), T = 0.3 + 0.1 * r[0];
    if (z > top) {
      n = 1e-6;
      ux = uy = uz = 0;
    }
    U[0] = n;
    U[1] = n * ux;
    U[2] = n * uy;
    U[3] = n * uz;
    U[4] = n * (0.5 * (ux * ux + uy * uy + uz * uz) + 1.5 * T);
  });
}

void compare_world_and_self(continuum::SolverSettings s, int steps, double top = 1e300) {
  s.gravity = 1.0;
  s.drive_gamma = 2.2;
  s.drive_omega = 1.1;
  s.model.density_floor = 1e-6;
  s.model.diffusivity_max = 5;
  continuum::Solver world(PETSC_COMM_WORLD, s), self(PETSC_COMM_SELF, s);
  layer_state(world, top);
  layer_state(self, top);
  for (int n = 0; n < steps; ++n) {
    const auto a = world.step(2.0, continuum::Limit::sample);
    const auto b = self.step(2.0, continuum::Limit::sample);
    ASSERT_EQ(a.dt, b.dt) << "step " << n;
    ASSERT_EQ(world.lid(), self.lid()) << "step " << n;
    if (s.active_density > 0) {
      ASSERT_LT(world.lid(), s.cells[2]) << "the lid must be below the ceiling";
    }
  }
  const auto w = gather_natural(world);
  const auto m = gather_natural(self);
  if (testsupport::rank() == 0) {
    ASSERT_EQ(w.size(), m.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < w.size(); ++i) differ += w[i] != m[i];
    EXPECT_EQ(differ, 0u) << "of " << w.size() << " values";
  }
  EXPECT_EQ(world.time(), self.time());
  const auto tw = world.totals(), ts = self.totals();  // exact sums: the same bits (mass_drift)
  EXPECT_EQ(tw.mass, ts.mass);
  EXPECT_EQ(tw.energy, ts.energy);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(tw.momentum[d], ts.momentum[d]) << d;
}

}  // namespace

TEST(Ranks, ThreeDimensionalGridIsRankIndependent) {
  ASSERT_EQ(testsupport::size(), 2);
  for (auto flux : {continuum::FluxScheme::central, continuum::FluxScheme::muscl, continuum::FluxScheme::muscl_z}) {
    auto s = box_settings({6, 4, 24}, {2, 2, 0.5}, true);
    s.model.flux = flux;
    s.scheme = continuum::Scheme::ssp2;
    compare_world_and_self(s, 25);
  }
}

TEST(Ranks, ColumnSplitInZIsRankIndependent) {
  auto s = box_settings({1, 1, 40}, {1, 1, 0.5}, true);
  s.model.bottom.thermal = continuum::ThermalBC::inelastic;
  s.scheme = continuum::Scheme::ssp3;
  compare_world_and_self(s, 40);
}

// The well-balanced z faces read two cells on either side of a face and mirror at the walls: a column
// split in z (each wall on another rank) and the 3-D grid.
TEST(Ranks, WellBalancedFacesAreRankIndependent) {
  for (bool column : {true, false}) {
    auto s = column ? box_settings({1, 1, 40}, {1, 1, 0.5}, true) : box_settings({6, 4, 24}, {2, 2, 0.5}, true);
    s.model.flux = continuum::FluxScheme::muscl_z;
    s.model.hydrostatic_reconstruction = true;
    s.scheme = continuum::Scheme::ssp2;
    compare_world_and_self(s, 30);
  }
}

// The contact pressure's force reads one cell on either side in every direction and the mirrored wall
// ghosts: a column split in z and the 3-D grid, with nu_s = 0.4 so that it acts in layer_state's bottom
// (nu up to ~0.48).
TEST(Ranks, ContactPressureIsRankIndependent) {
  for (bool column : {true, false}) {
    auto s = column ? box_settings({1, 1, 40}, {1, 1, 0.5}, true) : box_settings({6, 4, 24}, {2, 2, 0.5}, true);
    s.model.flux = continuum::FluxScheme::muscl_z;
    s.model.closures.contact_pressure = 1e-3;
    s.model.closures.contact_nu = 0.4;
    s.scheme = continuum::Scheme::ssp3;
    compare_world_and_self(s, 30);
  }
}

// The active height (solver.hpp): the lid's plane inside rank 0's planes, one below the ranks' boundary,
// on it and one above it (the column of 40 planes splits 20 + 20; the layer's highest plane denser than
// 1e-5 starts at 11, the lid margin planes above the next), and the 3-D grid. The planes near the lid
// mirror planes that another rank owns. On the 3-D grid of 80 planes the 2-rank run exchanges the planes
// below the lid only, through a DMDA 32 or 64 planes high (Solver::partial_exchange): the lid near
// plane 13 and near plane 35.
TEST(Ranks, LidIsRankIndependent) {
  struct Case {
    std::array<int, 3> cells;
    std::array<double, 3> spacing;
    int margin, steps;
    double top;
  };
  for (const Case& c : {Case{{1, 1, 40}, {1, 1, 0.5}, 4, 30, 6.0}, Case{{1, 1, 40}, {1, 1, 0.5}, 7, 30, 6.0},
                        Case{{1, 1, 40}, {1, 1, 0.5}, 8, 30, 6.0}, Case{{1, 1, 40}, {1, 1, 0.5}, 9, 30, 6.0},
                        Case{{6, 4, 80}, {2, 2, 0.5}, 4, 25, 4.0}, Case{{6, 4, 80}, {2, 2, 0.5}, 26, 25, 4.0}}) {
    auto s = box_settings(c.cells, c.spacing, true);
    s.model.flux = continuum::FluxScheme::muscl_z;
    s.scheme = continuum::Scheme::ssp3;
    s.active_density = 1e-5;
    s.active_margin = c.margin;
    compare_world_and_self(s, c.steps, c.top);
  }
}

// A rejected step (Solver::step) is a collective decision: a fast blob in cells 1-2 of every direction
// (rank 0's part on any 2-rank split; one forward-Euler step reaches one cell around it) makes the
// step's result inadmissible there only, and both ranks must redo the step at the same smaller size.
TEST(Ranks, RejectedStepsAreRankIndependent) {
  ASSERT_EQ(testsupport::size(), 2);
  auto s = box_settings({8, 8, 8}, {1, 1, 1}, false);
  s.model.closures.restitution = 1.0;
  s.scheme = continuum::Scheme::euler;
  s.cfl = 1e9;
  s.cooling_fraction = 1e9;
  s.dt_max = 16.0;
  s.dt_floor = 0;
  auto blob = [](continuum::Solver& solver) {
    solver.set_state([](int i, int j, int k, double* U) {
      const bool in = i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2;
      const double n = in ? 0.9 : 0.5, ux = in ? 1.5 : 0.0, T = 1.0;
      U[0] = n;
      U[1] = n * ux;
      U[2] = U[3] = 0;
      U[4] = n * (0.5 * ux * ux + 1.5 * T);
    });
  };
  continuum::Solver world(PETSC_COMM_WORLD, s), self(PETSC_COMM_SELF, s);
  blob(world);
  blob(self);
  std::size_t bad_on_rank1 = 0;  // the full step's inadmissible cells on rank 1 (must be none)
  {
    auto once = s;
    once.step_retries = 0;
    continuum::Solver probe(PETSC_COMM_WORLD, once);
    blob(probe);
    probe.step(1e300, continuum::Limit::cycle_end);
    probe.with_owned(
        [&](const double* u) { bad_on_rank1 = continuum::inadmissible_cells(probe.box().owned_cells(), u); });
    if (testsupport::rank() == 0) bad_on_rank1 = 0;
  }
  EXPECT_EQ(bad_on_rank1, 0u);
  const auto a = world.step(1e300, continuum::Limit::cycle_end);
  const auto b = self.step(1e300, continuum::Limit::cycle_end);
  EXPECT_GE(self.rejected_steps(), 1);
  EXPECT_EQ(world.rejected_steps(), self.rejected_steps());
  EXPECT_EQ(a.dt, b.dt);
  const auto w = gather_natural(world);
  const auto m = gather_natural(self);
  if (testsupport::rank() == 0) {
    EXPECT_EQ(w, m);
  }
}

TEST(Ranks, LoadedStatePerturbationKeepsMassVelocityAndTemperatureOnAnyRankCount) {
  // continuum::perturb_columns (-cont_initial_state_noise) on a state of 5 x 3 columns x 7 planes in natural
  // order, once on each rank alone over the whole state and once split over the world's ranks at a cell
  // that is not a column boundary: the same bits (the weighted mean is an exact sum). Each cell's u and T are
  // kept (the factor multiplies n, n u and E alike: ratios to 4 ulp), the total mass is kept to rounding
  // (1e-14 relative: one multiplication per cell), every cell of a column has its column's factor, and the
  // factors spread over (1 - 2a, 1 + 2a) with a standard deviation near a / sqrt(3) (15 columns: within 50 %).
  const int nx = 5, ny = 3, nz = 7, dof = continuum::ndof;
  const std::uint64_t columns = nx * ny, cells = columns * nz;
  const core::Philox rng(11, core::Stream::pattern_test);
  std::vector<double> state(cells * dof);
  for (std::uint64_t c = 0; c < cells; ++c) {
    const auto r = rng.uniforms(c, 0);
    const double n = 0.05 + r[0], ux = r[1] - 0.5, uy = r[2] - 0.5, uz = r[3] - 0.5, T = 0.2 + r[0] * r[1];
    const double w[dof] = {n, n * ux, n * uy, n * uz, n * (0.5 * (ux * ux + uy * uy + uz * uz) + 1.5 * T)};
    std::copy(w, w + dof, state.begin() + std::ptrdiff_t(c * dof));
  }
  const double a = 0.1;
  std::vector<double> self = state;
  continuum::perturb_columns(MPI_COMM_SELF, self, 0, columns, a, 7);

  int rank = 0, size = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::vector<int> counts(size), displs(size);
  for (int r = 0; r < size; ++r) {  // cell boundaries 0, 38, 76, ... (38 = 2 columns of 15 + 8 cells)
    const std::uint64_t lo = std::min<std::uint64_t>(cells, 38u * r), hi = r + 1 == size ? cells : 38u * (r + 1);
    displs[r] = int(lo * dof);
    counts[r] = int((std::max(hi, lo) - lo) * dof);
  }
  std::vector<double> mine(state.begin() + displs[rank], state.begin() + displs[rank] + counts[rank]);
  continuum::perturb_columns(PETSC_COMM_WORLD, mine, std::uint64_t(displs[rank]), columns, a, 7);
  std::vector<double> world(state.size());
  MPI_Allgatherv(mine.data(), counts[rank], MPI_DOUBLE, world.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 PETSC_COMM_WORLD);
  EXPECT_EQ(world, self) << "the split changed the bits";

  double m0 = 0, m1 = 0;
  std::vector<double> factor(columns, 0.0);
  for (std::uint64_t c = 0; c < cells; ++c) {
    const double* u = &state[c * dof];
    const double* v = &self[c * dof];
    m0 += u[0];
    m1 += v[0];
    const double f = v[0] / u[0];
    for (int d = 1; d < dof; ++d)
      EXPECT_NEAR(v[d], f * u[d], 4e-16 * std::abs(f * u[d])) << "cell " << c << " dof " << d;
    if (c < columns)
      factor[c] = f;
    else
      EXPECT_NEAR(f, factor[c % columns], 4e-16) << "cell " << c << ": not its column's factor";
  }
  EXPECT_NEAR(m1, m0, 1e-14 * m0);
  double s1 = 0, s2 = 0;
  for (double f : factor) {
    EXPECT_GT(f, 1 - 2 * a);
    EXPECT_LT(f, 1 + 2 * a);
    s1 += f;
    s2 += f * f;
  }
  const double sd = std::sqrt(s2 / double(columns) - (s1 / double(columns)) * (s1 / double(columns)));
  EXPECT_GT(sd, 0.5 * a / std::sqrt(3.0));
  EXPECT_LT(sd, 1.5 * a / std::sqrt(3.0));
  // Amplitude 0 leaves the state as it is.
  std::vector<double> same = state;
  continuum::perturb_columns(MPI_COMM_SELF, same, 0, columns, 0.0, 7);
  EXPECT_EQ(same, state);
}
