// The vectorised RHS kernel (rhs.cpp: SSE2, AVX2 and AVX-512 clones) against the face-by-face reference
// kernel (rhs_reference.cpp), bit for bit. The fast kernel is a restructuring of the same arithmetic
// (same operations in the same order per value), so any difference -- a reordered sum, a contracted
// multiply-add, a select that picks a different branch than the reference's if -- is a bug. The states
// cover every branch the kernels take: density and temperature below their floors, solid fractions in
// all three pieces of g0 (Carnahan-Starling, Torquato, the tangent beyond nu_max), the diffusivity cap
// on and off, the dense-transport clip, limiter slopes of both signs and zero, every flux scheme and
// limiter, every wall condition (inelastic walls take their own loop), the 3-D box and the 1-D column.
// The time-step rates (also vectorised) are compared with the direct per-cell loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "continuum/boundary.hpp"
#include "continuum/positivity.hpp"
#include "continuum/ring_buffer.hpp"
#include "continuum/time_step.hpp"
#include "core/rng.hpp"
#include "solver_fixtures.hpp"

using namespace cont_test;
using continuum::FluxScheme;
using continuum::Limiter;
using continuum::RhsVariant;

namespace {

// Random state keyed by the global cell index: a dense bottom (nu up to ~0.66, beyond nu_max = 0.63),
// a dilute top (n down to 1e-8, below the floor), random velocities of both signs, temperatures from
// below the floor to O(1); one cell in 16 gets a constant neighbourhood value (zero slopes).
void rough_state(continuum::Solver& s, std::uint64_t seed) {
  const auto& st = s.settings();
  const core::Philox rng(seed, core::Stream::pattern_test);
  s.set_state([&](int i, int j, int k, double* U) {
    const std::uint64_t id = std::uint64_t(i + st.cells[0] * (j + st.cells[1] * k));
    const auto r = rng.uniforms(id, 0), q = rng.uniforms(id, 1);
    const double frac = double(k) / st.cells[2];
    double n = 1.3 * std::pow(1e-8 / 1.3, frac) * (0.9 + 0.2 * r[0]);
    if (q[3] < 1.0 / 16) n = 0.5;
    const double ux = r[1] - 0.5, uy = 0.5 - r[2], uz = 2 * (r[3] - 0.5);
    const double T = q[0] < 0.1 ? 1e-9 : 0.5 * q[1];
    U[0] = n;
    U[1] = n * ux;
    U[2] = n * uy;
    U[3] = n * uz;
    U[4] = n * (0.5 * (ux * ux + uy * uy + uz * uz) + 1.5 * T);
  });
}

struct Variant {
  std::string name;
  continuum::SolverSettings s;
};

// Number of RHS values of each supported fast variant that differ from the reference's (all must be 0).
void expect_identical(const Variant& v) {
  continuum::Solver solver(PETSC_COMM_SELF, v.s);
  rough_state(solver, 11);
  solver.kernel().set_variant(RhsVariant::reference);
  const auto ref = rhs_of(solver, 0.3);
  int tested = 0;
  for (auto var : {RhsVariant::portable, RhsVariant::avx2, RhsVariant::avx512}) {
    if (!continuum::rhs_variant_supported(var)) continue;
    solver.kernel().set_variant(var);
    const auto r = rhs_of(solver, 0.3);
    ASSERT_EQ(r.size(), ref.size());
    std::size_t differ = 0, nonfinite = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      // Compare the bits (NaN == NaN would fail a value comparison; the states here give none).
      differ += std::memcmp(&r[i], &ref[i], sizeof(double)) != 0;
      nonfinite += !std::isfinite(ref[i]);
    }
    EXPECT_EQ(differ, 0u) << v.name << " " << continuum::rhs_variant_name(var) << ": of " << r.size();
    EXPECT_EQ(nonfinite, 0u) << v.name;
    ++tested;
  }
  EXPECT_GE(tested, 1);
}

continuum::SolverSettings base(std::array<int, 3> cells, bool walls) {
  auto s = box_settings(cells, {2.0, 1.5, 0.25}, walls);
  s.gravity = 1.0;
  s.drive_gamma = 2.2;
  s.drive_omega = 1.3;
  s.model.density_floor = 1e-6;
  s.model.temperature_floor = 1e-6;
  s.model.diffusivity_max = 3;
  return s;
}

}  // namespace

TEST(Kernel, FastVariantsEqualReferenceBitForBit) {
  std::vector<Variant> vs;
  for (auto flux : {FluxScheme::central, FluxScheme::rusanov, FluxScheme::muscl, FluxScheme::muscl_z})
    for (bool walls : {true, false}) {
      auto s = base({7, 5, 24}, walls);
      s.model.flux = flux;
      vs.push_back({"3-D flux " + std::to_string(int(flux)) + (walls ? " walls" : " periodic"), s});
    }
  for (auto lim : {Limiter::minmod, Limiter::van_leer, Limiter::none}) {
    auto s = base({6, 6, 20}, true);
    s.model.flux = FluxScheme::muscl;
    s.model.limiter = lim;
    vs.push_back({"limiter " + std::to_string(int(lim)), s});
  }
  {
    auto s = base({6, 5, 20}, true);  // both walls inelastic, no slip; cooling off; no cap; clip
    s.model.bottom = {continuum::TangentialBC::no_slip, continuum::ThermalBC::inelastic, 0.6, 1.0};
    s.model.top = {continuum::TangentialBC::no_slip, continuum::ThermalBC::inelastic, 0.8, 1.0};
    s.model.cooling = false;
    s.model.diffusivity_max = 0;
    s.model.closures.nu_transport = 0.6;
    vs.push_back({"inelastic walls", s});
  }
  {
    auto s = base({5, 6, 20}, true);  // thermal plate, inelastic ceiling; no lateral dissipation
    s.model.bottom = {continuum::TangentialBC::free_slip, continuum::ThermalBC::thermal, 0.7, 0.8};
    s.model.top.thermal = continuum::ThermalBC::inelastic;
    s.model.lateral_dissipation = 0;
    vs.push_back({"thermal plate", s});
  }
  {
    auto s = base({7, 5, 24}, true);  // the contact pressure (added after either kernel)
    s.model.flux = FluxScheme::muscl_z;
    s.model.closures.contact_pressure = 1e-4;
    vs.push_back({"contact pressure", s});
    s.model.closures.contact_upwind = true;  // its sound speed in the faces' wave speed too
    vs.push_back({"contact pressure upwind", s});
  }
  for (double eps4 : {1.0 / 32.0, 0.0}) {
    auto s = base({7, 5, 24}, true);  // muscl_z with the sensor-switched lateral second difference
    s.model.flux = FluxScheme::muscl_z;
    s.model.lateral_shock = 0.5;
    s.model.lateral_dissipation = eps4;
    vs.push_back({"lateral shock eps4 " + std::to_string(eps4), s});
  }
  for (auto flux : {FluxScheme::central, FluxScheme::muscl_z}) {
    auto s = base({1, 1, 64}, true);  // the column
    s.model.flux = flux;
    s.model.bottom.thermal = continuum::ThermalBC::inelastic;
    vs.push_back({"column flux " + std::to_string(int(flux)), s});
  }
  for (auto flux : {FluxScheme::central, FluxScheme::muscl_z})
    for (std::array<int, 3> cells : {std::array<int, 3>{7, 5, 24}, std::array<int, 3>{1, 1, 3000}}) {
      auto s = base(cells, true);  // the energy-conserving gravity work (3-D, and a column of several slabs)
      s.model.flux = flux;
      s.model.gravity_work = continuum::ModelParams::GravityWork::face;
      vs.push_back({"face gravity work, flux " + std::to_string(int(flux)) + " cells " + std::to_string(cells[2]), s});
    }
  // The well-balanced z faces (-cont_hydrostatic_reconstruction): 3-D with walls (plain, inelastic
  // walls through the wall instance, a thermal plate), periodic, every limiter, and the column over
  // several slabs. The rough state mixes cells whose scale height is above and below dz (both branches).
  for (auto flux : {FluxScheme::muscl, FluxScheme::muscl_z})
    for (bool walls : {true, false}) {
      auto s = base({7, 5, 24}, walls);
      s.model.flux = flux;
      s.model.hydrostatic_reconstruction = true;
      vs.push_back({"hydrostatic flux " + std::to_string(int(flux)) + (walls ? " walls" : " periodic"), s});
    }
  for (auto lim : {Limiter::minmod, Limiter::van_leer, Limiter::none}) {
    auto s = base({6, 6, 20}, true);
    s.model.flux = FluxScheme::muscl_z;
    s.model.limiter = lim;
    s.model.hydrostatic_reconstruction = true;
    s.model.bottom = {continuum::TangentialBC::no_slip, continuum::ThermalBC::inelastic, 0.6, 1.0};
    s.model.top = {continuum::TangentialBC::free_slip, continuum::ThermalBC::thermal, 0.7, 0.8};
    vs.push_back({"hydrostatic limiter " + std::to_string(int(lim)) + " inelastic plate, thermal ceiling", s});
  }
  {
    auto s = base({1, 1, 3000}, true);
    s.model.flux = FluxScheme::muscl_z;
    s.model.hydrostatic_reconstruction = true;
    vs.push_back({"hydrostatic long column", s});
  }
  {
    auto s = base({1, 1, 3000}, true);  // a column longer than one slab of the kernel
    vs.push_back({"long column", s});
  }
  {
    auto s = base({21, 21, 13}, true);  // slabs of 2 planes and a last one of 1
    vs.push_back({"wide box", s});
  }
  // The temperature-dependent restitution law (-cont_restitution_law bizon_thermal): the law's table
  // lookups in the primitives and the MUSCL faces, every flux and limiter, walls and the column.
  for (auto flux : {FluxScheme::central, FluxScheme::rusanov, FluxScheme::muscl, FluxScheme::muscl_z})
    for (bool walls : {true, false}) {
      auto s = base({7, 5, 24}, walls);
      s.model.flux = flux;
      s.model.closures.law = continuum::RestitutionLaw::bizon_thermal;
      vs.push_back({"thermal law, flux " + std::to_string(int(flux)) + (walls ? " walls" : " periodic"), s});
    }
  for (auto lim : {Limiter::minmod, Limiter::van_leer, Limiter::none}) {
    auto s = base({6, 6, 20}, true);
    s.model.flux = FluxScheme::muscl;
    s.model.limiter = lim;
    s.model.closures.law = continuum::RestitutionLaw::bizon_thermal;
    vs.push_back({"thermal law, limiter " + std::to_string(int(lim)), s});
  }
  {
    auto s = base({1, 1, 3000}, true);
    s.model.closures.law = continuum::RestitutionLaw::bizon_thermal;
    vs.push_back({"thermal law, long column", s});
  }
  for (const auto& v : vs) expect_identical(v);
}

// The law changes the RHS (the check above would pass if it were ignored by every kernel alike).
TEST(Kernel, ThermalRestitutionLawChangesTheRhs) {
  auto s = base({7, 5, 24}, true);
  std::vector<double> r[2];
  for (int law = 0; law < 2; ++law) {
    s.model.closures.law = law ? continuum::RestitutionLaw::bizon_thermal : continuum::RestitutionLaw::constant;
    continuum::Solver solver(PETSC_COMM_SELF, s);
    rough_state(solver, 11);
    r[law] = rhs_of(solver, 0.3);
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < r[0].size(); ++i) differ += r[0][i] != r[1][i];
  EXPECT_GT(differ, r[0].size() / 2);
}

// The contact pressure's force (rhs.hpp, add_contact_pressure) on the rough state: the difference it
// makes to the RHS (on minus off, the reference kernel and the fast one alike) is a pure momentum
// exchange between cells, summing to zero over a periodic box (round-off of 840 terms: bound 1e-14 of
// the sum of their magnitudes), and, cell by cell, its energy part is the work u . d(n u)/dt of its
// momentum part (u with the floored n), so the temperature's rate is untouched (to 1e-12 relative of
// the largest energy change); it acts where nu > nu_s only, in
// the dense cells.
TEST(Kernel, ContactPressureExchangesMomentumAndLeavesTheTemperatureAlone) {
  for (auto var : {RhsVariant::reference, RhsVariant::best}) {
    auto s = base({7, 5, 24}, false);
    s.model.flux = FluxScheme::central;
    std::vector<double> r[2], state;
    for (int on = 0; on < 2; ++on) {
      s.model.closures.contact_pressure = on ? 1e-4 : 0.0;
      continuum::Solver solver(PETSC_COMM_SELF, s);
      rough_state(solver, 5);
      solver.kernel().set_variant(var);
      r[on] = rhs_of(solver, 0.3);
      if (on) for_owned(solver, [&](int, int, int, const double* U) { state.insert(state.end(), U, U + ndof); });
    }
    double sum[3] = {0, 0, 0}, size[3] = {0, 0, 0}, worst = 0, scale = 0;
    std::size_t acted = 0, dense = 0;
    for (std::size_t c = 0; c * ndof < state.size(); ++c) {
      const double* U = &state[ndof * c];
      double d[ndof];
      for (int q = 0; q < ndof; ++q) d[q] = r[1][ndof * c + q] - r[0][ndof * c + q];
      for (int q = 0; q < 3; ++q) sum[q] += d[1 + q], size[q] += std::fabs(d[1 + q]);
      const double work = (U[1] * d[1] + U[2] * d[2] + U[3] * d[3]) / std::max(U[0], s.model.density_floor);
      worst = std::max(worst, std::fabs(d[4] - work));
      scale = std::max(scale, std::fabs(d[4]));
      acted += d[1] != 0 || d[2] != 0 || d[3] != 0;
      dense += continuum::Closures::solid_fraction(U[0]) > 0.5;
    }
    std::printf(
        "%s: sum of the momentum change %.2e %.2e %.2e; |dE - u.dm| %.2e of %.2e; %zu cells acted on, %zu dense\n",
        continuum::rhs_variant_name(var), sum[0], sum[1], sum[2], worst, scale, acted, dense);
    for (int q = 0; q < 3; ++q) EXPECT_LE(std::fabs(sum[q]), 1e-14 * size[q]) << q;
    EXPECT_LE(worst, 1e-12 * scale);
    EXPECT_GT(scale, 1.0);
    EXPECT_GE(acted, dense);  // every dense cell and its neighbours see a gradient
    EXPECT_GT(dense, 10u);
  }
}

// -cont_contact_upwind puts the contact pressure's sound speed into the upwind faces' wave speed: the RHS
// of the rough state's dense cells changes (the bit-for-bit comparison above would pass if every kernel
// ignored it alike); the central flux, which has no wave speed, is unchanged.
TEST(Kernel, ContactUpwindChangesTheUpwindFluxesOnly) {
  for (auto flux : {FluxScheme::muscl_z, FluxScheme::central}) {
    auto s = base({7, 5, 24}, true);
    s.model.flux = flux;
    s.model.closures.contact_pressure = 1e-4;
    std::vector<double> r[2];
    for (int up = 0; up < 2; ++up) {
      s.model.closures.contact_upwind = up == 1;
      continuum::Solver solver(PETSC_COMM_SELF, s);
      rough_state(solver, 11);
      r[up] = rhs_of(solver, 0.3);
    }
    std::size_t differ = 0;
    for (std::size_t i = 0; i < r[0].size(); ++i) differ += r[0][i] != r[1][i];
    if (flux == FluxScheme::central) {
      EXPECT_EQ(differ, 0u);
    } else {
      EXPECT_GT(differ, 100u);
    }
  }
}

// The active height (solver.hpp): under a lid at plane L the RHS of the planes below it is, bit for bit,
// the RHS of a grid L planes high with an adiabatic free-slip ceiling (whatever the true ceiling's
// condition: here inelastic, so a wall loss at the lid would show), for the reference and every fast
// variant, and exactly zero above the lid. rough_state's densities fall from 1.3 at the plate to 1e-8
// at the top (one cell in 16 at 0.5): a lid density of 0.6 puts the highest denser plane at k = 1.
TEST(Kernel, LidIsAnAdiabaticCeilingAtItsPlane) {
  for (auto flux : {FluxScheme::central, FluxScheme::muscl_z})
    for (bool wb : {false, true})
      for (std::array<int, 3> cells : {std::array<int, 3>{7, 5, 24}, std::array<int, 3>{1, 1, 24}}) {
        if (wb && flux == FluxScheme::central) continue;
        auto s = base(cells, true);
        s.model.flux = flux;
        s.model.hydrostatic_reconstruction = wb;
        s.model.top = {continuum::TangentialBC::no_slip, continuum::ThermalBC::inelastic, 0.5, 1.0};
        s.active_density = 0.6;
        s.active_margin = 8;
        continuum::Solver lidded(PETSC_COMM_SELF, s);
        rough_state(lidded, 11);
        const int L = lidded.update_lid();
        ASSERT_GT(L, 4);
        ASSERT_LT(L, cells[2] - 4) << "the lid must sit inside the grid for the test to mean something";
        auto low = s;
        low.cells[2] = L;
        low.model.top = continuum::WallBC{};
        low.active_density = 0;
        continuum::Solver lower(PETSC_COMM_SELF, low);
        // The same state on the lower grid: rough_state keys on the cell index and the height fraction, so
        // copy the lidded solver's planes below L instead.
        lidded.with_owned([&](const double* u) {
          lower.set_state([&](int i, int j, int k, double* U) {
            const std::size_t c = std::size_t(i) + std::size_t(cells[0]) * (std::size_t(j) + std::size_t(cells[1]) * k);
            for (int d = 0; d < ndof; ++d) U[d] = u[ndof * c + d];
          });
        });
        for (auto var : {RhsVariant::reference, RhsVariant::portable, RhsVariant::avx2, RhsVariant::avx512}) {
          if (!continuum::rhs_variant_supported(var)) continue;
          lidded.kernel().set_variant(var);
          lower.kernel().set_variant(var);
          const auto a = rhs_of(lidded, 0.3), b = rhs_of(lower, 0.3);
          ASSERT_EQ(a.size() * std::size_t(L), b.size() * std::size_t(cells[2]));
          std::size_t differ = 0, nonzero_above = 0, nonzero_below = 0;
          for (std::size_t i = 0; i < b.size(); ++i) {
            differ += std::memcmp(&a[i], &b[i], sizeof(double)) != 0;
            nonzero_below += a[i] != 0;
          }
          for (std::size_t i = b.size(); i < a.size(); ++i) nonzero_above += a[i] != 0;
          const std::string what = std::string(continuum::rhs_variant_name(var)) + " flux " +
                                   std::to_string(int(flux)) + (wb ? " well-balanced" : "") + " cells " +
                                   std::to_string(cells[0]);
          EXPECT_EQ(differ, 0u) << what << ": of " << b.size() << " values below the lid at " << L;
          EXPECT_EQ(nonzero_above, 0u) << what;
          EXPECT_GT(nonzero_below, b.size() / 2) << what;
        }
      }
}

// Between steps the lid scan and the floors visit only the planes below the lid (those above kept their
// state); a state set from outside (set_state, from_natural) must be scanned whole: a layer raised
// between two steps moves the lid up at the next step (a scan from the old lid down would keep it at 10).
TEST(Kernel, LidFollowsAStateSetBetweenSteps) {
  auto s = base({5, 4, 40}, true);
  s.model.flux = FluxScheme::muscl_z;
  s.active_margin = 2;
  s.active_density = 0.5;
  s.dt_max = 1e-4;
  auto layer = [&](continuum::Solver& solver, double top) {
    solver.set_state([&](int, int, int k, double* U) {
      const double z = (k + 0.5) * 0.25, n = z < top ? 0.8 : 1e-6;
      U[0] = n;
      U[1] = U[2] = U[3] = 0;
      U[4] = 1.5 * n * 0.5;
    });
  };
  continuum::Solver solver(PETSC_COMM_SELF, s), other(PETSC_COMM_SELF, s);
  layer(solver, 2.0);
  solver.step(1e300, continuum::Limit::cycle_end);
  solver.step(1e300, continuum::Limit::cycle_end);
  EXPECT_EQ(solver.lid(), 10);
  layer(solver, 7.0);
  solver.step(1e300, continuum::Limit::cycle_end);
  EXPECT_EQ(solver.lid(), 30) << "set_state";
  layer(solver, 2.0);
  solver.step(1e300, continuum::Limit::cycle_end);
  EXPECT_EQ(solver.lid(), 10);
  layer(other, 7.0);
  Vec nat_other = other.create_natural(), nat = solver.create_natural();
  other.to_natural(nat_other);
  VecCopy(nat_other, nat);
  solver.from_natural(nat);
  VecDestroy(&nat);
  VecDestroy(&nat_other);
  solver.step(1e300, continuum::Limit::cycle_end);
  EXPECT_EQ(solver.lid(), 30) << "from_natural";
}

// The RHS vector's planes above the lid are zero however the lid moved since the vector was last written
// (the solver clears only what an unchanged vector may hold: Solver::rhs_impl), and a vector changed in
// between is cleared whole.
TEST(Kernel, PlanesAboveTheLidGetAZeroRhsWhereverTheLidWas) {
  auto s = base({5, 4, 40}, true);
  s.model.flux = FluxScheme::muscl_z;
  s.active_margin = 2;
  s.active_density = 0.5;  // the highest dense plane is the last below `top`, the lid 2 planes above the next
  continuum::Solver solver(PETSC_COMM_SELF, s);
  auto layer = [&](double top) {  // dense below `top` (sigma), the floor above
    solver.set_state([&](int, int, int k, double* U) {
      const double z = (k + 0.5) * 0.25, n = z < top ? 0.8 : 1e-6;
      U[0] = n;
      U[1] = U[2] = 0;
      U[3] = 0.01 * n;
      U[4] = 1.5 * n * 0.5;
    });
  };
  Vec F;
  VecDuplicate(solver.state(), &F);
  const std::size_t per_plane = 5 * 4 * ndof;
  auto check = [&](int expect_lid, const char* what) {
    const int L = solver.update_lid();
    EXPECT_EQ(L, expect_lid) << what;
    solver.rhs(0.3, solver.state(), F);
    const double* f;
    VecGetArrayRead(F, &f);
    std::size_t nonzero_above = 0, nonzero_below = 0;
    for (std::size_t i = 0; i < 40 * per_plane; ++i) (i < L * per_plane ? nonzero_below : nonzero_above) += f[i] != 0;
    VecRestoreArrayRead(F, &f);
    EXPECT_EQ(nonzero_above, 0u) << what;
    EXPECT_GT(nonzero_below, 0u) << what;
  };
  layer(5.0);  // planes 0..19 dense: lid 22
  check(22, "first call");
  layer(2.0);  // planes 0..7: lid 10, the vector unchanged since the call under lid 22
  check(10, "lid lowered");
  layer(7.0);  // planes 0..27: lid 30
  check(30, "lid raised");
  layer(2.0);
  VecSet(F, 1.0);  // changed by someone else: the whole part above the lid must be cleared
  check(10, "vector changed in between");
  VecDestroy(&F);
}

// The work window slides through mirrored rings (ring_buffer.hpp): the same kernel with the plain
// buffers (the fallback where the double mapping is not available: the kept planes are moved) gives
// the reference's bits too, over boxes whose window wraps around its ring several times.
TEST(Kernel, PlainWorkBuffersEqualReferenceBitForBit) {
  continuum::MirroredRing::set_mirroring_enabled(false);
  auto wide = base({21, 21, 13}, true);
  auto column = base({1, 1, 3000}, true);
  expect_identical({"wide box, plain buffers", wide});
  expect_identical({"long column, plain buffers", column});
  continuum::MirroredRing::set_mirroring_enabled(true);
}

TEST(Kernel, MirroredRingAliasesItsSecondHalf) {
  continuum::MirroredRing r;
  r.reserve(1000);
  ASSERT_TRUE(r.mirrored()) << "memfd_create/mmap double mapping unavailable";
  const std::size_t cap = r.capacity();
  EXPECT_GE(cap, 1000u);
  EXPECT_EQ(cap * sizeof(double) % 4096, 0u);
  // A window written across the end of the ring reads back at the start, and the other way round.
  for (std::size_t i = 0; i < 300; ++i) r.data()[cap - 100 + i] = double(i);
  for (std::size_t i = 100; i < 300; ++i) EXPECT_EQ(r.data()[i - 100], double(i));
  r.data()[5] = -1.0;
  EXPECT_EQ(r.data()[cap + 5], -1.0);
  r.reserve(10);  // smaller: keeps the storage
  EXPECT_EQ(r.capacity(), cap);
}

// The bit-for-bit cases above would pass vacuously if the well-balanced branch never acted on the rough
// state: there it must change the RHS (reference kernel, 3-D muscl_z with walls, and the column).
TEST(Kernel, HydrostaticFacesActOnTheRoughState) {
  for (std::array<int, 3> cells : {std::array<int, 3>{7, 5, 24}, std::array<int, 3>{1, 1, 64}}) {
    std::vector<double> r[2];
    for (int h = 0; h < 2; ++h) {
      auto s = base(cells, true);
      s.model.flux = FluxScheme::muscl_z;
      s.model.hydrostatic_reconstruction = h == 1;
      continuum::Solver solver(PETSC_COMM_SELF, s);
      rough_state(solver, 11);
      solver.kernel().set_variant(RhsVariant::reference);
      r[h] = rhs_of(solver, 0.3);
    }
    std::size_t differ = 0;
    for (std::size_t i = 0; i < r[0].size(); ++i) differ += r[0][i] != r[1][i];
    std::printf("cells %d x %d x %d: the well-balanced faces change %zu of %zu RHS values\n", cells[0], cells[1],
                cells[2], differ, r[0].size());
    EXPECT_GT(differ, r[0].size() / 10);
  }
}

TEST(Kernel, VariantSelection) {
  EXPECT_TRUE(continuum::rhs_variant_supported(RhsVariant::portable));
  EXPECT_TRUE(continuum::rhs_variant_supported(RhsVariant::reference));
  continuum::RhsKernel k(continuum::ModelParams{}, RhsVariant::best);
  EXPECT_NE(k.variant(), RhsVariant::best);
  EXPECT_NE(k.variant(), RhsVariant::reference);
  EXPECT_TRUE(continuum::rhs_variant_supported(k.variant()));
}

// The time-step rates (time_step.cpp, vectorised in chunks) against the direct per-cell loop written
// out here: the same maxima to the bit, including the non-finite check.
TEST(Kernel, RatesEqualDirectPerCellLoop) {
  for (int c = 0; c < 4; ++c) {
    const bool column = c % 2, law = c >= 2;  // law: the temperature-dependent restitution law
    auto s = base(column ? std::array<int, 3>{1, 1, 700} : std::array<int, 3>{9, 7, 30}, true);
    if (law) s.model.closures.law = continuum::RestitutionLaw::bizon_thermal;
    continuum::Solver solver(PETSC_COMM_SELF, s);
    rough_state(solver, 5);
    const auto& b = solver.box();
    const auto& m = solver.settings().model;
    const auto& cl = solver.kernel().closures();
    continuum::Rates fast, direct;
    solver.with_owned([&](const double* u) {
      fast = continuum::local_rates(b, u, m, cl);
      double inv[3], inv2 = 0;
      for (int d = 0; d < 3; ++d) {
        inv[d] = b.active(d) ? 1.0 / m.spacing[d] : 0.0;
        inv2 += inv[d] * inv[d];
      }
      for (std::size_t c = 0; c < b.owned_cells(); ++c) {
        const auto w = continuum::to_primitive(u + ndof * c, m);
        auto k = cl.evaluate_with_sound_speed(w.n, w.T);
        continuum::cap_diffusivities(k, w.n, m);
        const double cs = std::sqrt(k.c2);
        const double adv =
            (std::fabs(w.ux) + cs) * inv[0] + (std::fabs(w.uy) + cs) * inv[1] + (std::fabs(w.uz) + cs) * inv[2];
        const double in = 1.0 / w.n;
        direct.advective = std::max(direct.advective, adv);
        direct.viscous = std::max(direct.viscous, 2.0 * ((4.0 / 3.0) * k.mu + k.lambda) * in * inv2);
        direct.conductive = std::max(direct.conductive, 2.0 * k.kappa * in * (2.0 / 3.0) * inv2);
        direct.cooling = std::max(direct.cooling, k.gamma * in * (2.0 / 3.0) / w.T);
        direct.nu_max = std::max(direct.nu_max, continuum::Closures::solid_fraction(u[ndof * c]));
      }
    });
    EXPECT_EQ(fast.advective, direct.advective) << column;
    EXPECT_EQ(fast.nu_max, direct.nu_max) << column;
    EXPECT_EQ(fast.viscous, direct.viscous) << column;
    EXPECT_EQ(fast.conductive, direct.conductive) << column;
    EXPECT_EQ(fast.cooling, direct.cooling) << column;
    EXPECT_GT(direct.viscous, 0);
  }
}

// The single-rank ghost exchange (boundary.cpp) against PETSc's DMGlobalToLocal: every cell of the
// ghosted block except the wall layers (fill_wall_ghosts writes those) equal to the bit, for 3-D and
// column grids, walls and periodic z, ghost widths 1 and 2; and the RHS through either path identical.
TEST(Kernel, SerialGhostExchangeEqualsDMGlobalToLocal) {
  for (bool column : {false, true})
    for (bool walls : {true, false})
      for (auto flux : {FluxScheme::central, FluxScheme::muscl_z}) {
        auto s = base(column ? std::array<int, 3>{1, 1, 30} : std::array<int, 3>{7, 5, 12}, walls);
        s.model.flux = flux;
        continuum::Solver solver(PETSC_COMM_SELF, s);
        rough_state(solver, 3);
        const auto& b = solver.box();
        Vec local;
        ASSERT_EQ(DMCreateLocalVector(solver.dm(), &local), 0);
        ASSERT_EQ(DMGlobalToLocalBegin(solver.dm(), solver.state(), INSERT_VALUES, local), 0);
        ASSERT_EQ(DMGlobalToLocalEnd(solver.dm(), solver.state(), INSERT_VALUES, local), 0);
        std::vector<double> mine(ndof * b.ghost_cells(), -1.0);
        solver.with_owned([&](const double* u) { continuum::serial_ghost_exchange(b, s.model, u, mine.data()); });
        const double* petsc = nullptr;
        VecGetArrayRead(local, &petsc);
        std::size_t compared = 0, differ = 0;
        for (int k = b.ghost_start[2]; k < b.ghost_start[2] + b.ghost_size[2]; ++k) {
          if (walls && (k < 0 || k >= b.global[2])) continue;
          for (int j = b.ghost_start[1]; j < b.ghost_start[1] + b.ghost_size[1]; ++j)
            for (int i = b.ghost_start[0]; i < b.ghost_start[0] + b.ghost_size[0]; ++i)
              for (int c = 0; c < ndof; ++c) {
                const std::size_t at = ndof * b.ghost_index(i, j, k) + c;
                differ += std::memcmp(&mine[at], &petsc[at], sizeof(double)) != 0;
                ++compared;
              }
        }
        VecRestoreArrayRead(local, &petsc);
        VecDestroy(&local);
        EXPECT_EQ(differ, 0u) << "column " << column << " walls " << walls << " of " << compared;
        // Every ghost cell compared is a periodic image (the walled column has no others).
        if (!(column && walls)) {
          EXPECT_GT(compared, ndof * b.owned_cells());
        }

        const auto direct = rhs_of(solver, 0.2);
        continuum::Solver::s_force_scatter = true;
        continuum::Solver scatter(PETSC_COMM_SELF, s);
        continuum::Solver::s_force_scatter = false;
        rough_state(scatter, 3);
        const auto via_petsc = rhs_of(scatter, 0.2);
        ASSERT_EQ(direct.size(), via_petsc.size());
        std::size_t rdiff = 0;
        for (std::size_t i = 0; i < direct.size(); ++i) rdiff += std::memcmp(&direct[i], &via_petsc[i], 8) != 0;
        EXPECT_EQ(rdiff, 0u) << "column " << column << " walls " << walls;
      }
}

// Steps under a lid give the same bits whichever ghost exchange runs: the serial copy, and PETSc's scatter
// (forced on one rank), for the column and the 3-D grid of 80 planes (the lid's own TS of 32 planes where
// the exchange allows it). Regression: the 1-rank column with the forced scatter once stepped the lid's
// 32-plane TS through the whole grid's scatter, which needs the whole state vector.
TEST(Kernel, LidStepsEqualWithEitherGhostExchange) {
  for (std::array<int, 3> cells : {std::array<int, 3>{1, 1, 80}, std::array<int, 3>{5, 4, 80}}) {
    auto s = base(cells, true);
    s.model.flux = FluxScheme::muscl_z;
    s.scheme = continuum::Scheme::ssp3;
    s.active_density = 0.6;
    s.active_margin = 8;
    std::vector<double> state[2];
    for (int forced = 0; forced < 2; ++forced) {
      continuum::Solver::s_force_scatter = forced == 1;
      continuum::Solver solver(PETSC_COMM_SELF, s);
      continuum::Solver::s_force_scatter = false;
      rough_state(solver, 5);
      for (int n = 0; n < 10; ++n) {
        solver.step(1.0, continuum::Limit::sample);
        ASSERT_LT(solver.lid(), cells[2]) << "the lid must be below the ceiling";
      }
      solver.with_owned([&](const double* u) { state[forced].assign(u, u + ndof * solver.box().owned_cells()); });
    }
    std::size_t differ = 0;
    for (std::size_t i = 0; i < state[0].size(); ++i) differ += std::memcmp(&state[0][i], &state[1][i], 8) != 0;
    EXPECT_EQ(differ, 0u) << "cells " << cells[0] << " x " << cells[1] << " x " << cells[2];
  }
}

TEST(Floors, SpeedCeilingSlowsAFastCellAndKeepsItsInternalEnergy) {
  // -cont_speed_max: a near-vacuum cell at |u| = 30 (n = 1e-6, T = 2) is slowed to u_max = 20 along its
  // direction with T kept, counted with the speed it had (30; the kinetic energy removed is not summed,
  // see positivity.hpp); a cell at |u| = 10 is untouched; with the ceiling off (0, the default) neither changes.
  // Round-off: E - kinetic in a cell whose kinetic energy is 150 times the internal one, ~1e-13 relative; bound 1e-10.
  continuum::Box b;
  b.global = b.size = b.ghost_size = {1, 1, 2};
  continuum::ModelParams m;
  const double n = 1e-6, T = 2.0, dir[3] = {0.6, -0.8, 0.0};
  auto cell = [&](double speed, double* U) {
    U[0] = n;
    for (int d = 0; d < 3; ++d) U[1 + d] = n * speed * dir[d];
    U[4] = n * (0.5 * speed * speed + 1.5 * T);
  };
  double u[2 * continuum::ndof], before[2 * continuum::ndof];
  cell(30.0, u);
  cell(10.0, u + continuum::ndof);
  std::copy(u, u + 2 * continuum::ndof, before);
  EXPECT_EQ(continuum::enforce_floors(b, m, u).speed_cells, 0);
  EXPECT_TRUE(std::equal(u, u + 2 * continuum::ndof, before));
  m.speed_max = 20;
  const continuum::FloorReport r = continuum::enforce_floors(b, m, u);
  EXPECT_EQ(r.speed_cells, 1);
  EXPECT_EQ(r.temperature_cells, 0);
  EXPECT_EQ(r.energy_added.value(), 0.0);  // the removed kinetic energy is not summed
  EXPECT_NEAR(r.speed_seen, 30.0, 1e-12);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(u[1 + d] / n, 20.0 * dir[d], 1e-12) << d;
  const double kin = 0.5 * (u[1] * u[1] + u[2] * u[2] + u[3] * u[3]) / n;
  EXPECT_NEAR((u[4] - kin) / (1.5 * n), T, 1e-10 * T);
  EXPECT_TRUE(std::equal(u + continuum::ndof, u + 2 * continuum::ndof, before + continuum::ndof));
}

TEST(Floors, TemperatureCeilingClipsACellWithoutSummingWhatItRemoves) {
  // -cont_temperature_max (positivity.hpp): a cell at T = 80 (n = 1e-6, moving at |u| = 3) is clipped to
  // T_max = 50 with its velocity kept and counted in temperature_cells; the energy it loses is not summed
  // into energy_added (the floor_energy of the summary): near-vacuum ejecta reach energies beyond the exact
  // sums' range. A cell at T = 40 beside it is untouched. Round-off: bound 1e-12 relative.
  continuum::Box b;
  b.global = b.size = b.ghost_size = {1, 1, 2};
  continuum::ModelParams m;
  m.temperature_max = 50;
  const double n = 1e-6;
  auto cell = [&](double T, double* U) {
    U[0] = n, U[1] = n * 3.0, U[2] = 0.0, U[3] = 0.0;
    U[4] = n * (0.5 * 9.0 + 1.5 * T);
  };
  double u[2 * continuum::ndof], before[2 * continuum::ndof];
  cell(80.0, u);
  cell(40.0, u + continuum::ndof);
  std::copy(u, u + 2 * continuum::ndof, before);
  const continuum::FloorReport r = continuum::enforce_floors(b, m, u);
  EXPECT_EQ(r.temperature_cells, 1);
  EXPECT_EQ(r.density_cells, 0);
  EXPECT_EQ(r.energy_added.value(), 0.0);
  EXPECT_EQ(u[1], before[1]);
  EXPECT_NEAR((u[4] / n - 4.5) / 1.5, 50.0, 1e-12 * 50.0);
  EXPECT_TRUE(std::equal(u + continuum::ndof, u + 2 * continuum::ndof, before + continuum::ndof));
}

TEST(Floors, ARunawayCellsTermIsCountedNotSummed) {
  // A cell below the density floor holding E = 1e20 (a near-vacuum ejecta cell of an MD start): it is reset
  // as any other, its mass deficit summed, its energy term (-1e20, beyond the exact sums' range of 2^46)
  // counted in runaway_terms instead of aborting the run; a plain reset beside it is summed as before.
  continuum::Box b;
  b.global = b.size = b.ghost_size = {1, 1, 2};
  continuum::ModelParams m;
  double u[2 * continuum::ndof] = {-1e-8, 1.0, 0.0, 0.0, 1e20, -1e-8, 0.0, 0.0, 0.0, 1e-3};
  const continuum::FloorReport r = continuum::enforce_floors(b, m, u);
  EXPECT_EQ(r.density_cells, 2);
  EXPECT_EQ(r.runaway_terms, 1);
  EXPECT_NEAR(r.mass_added.value(), 2 * (m.density_floor + 1e-8), 1e-20);
  EXPECT_NEAR(r.energy_added.value(), 1.5 * m.density_floor * m.temperature_floor - 1e-3, 1e-15);  // the plain cell's
  EXPECT_EQ(u[0], m.density_floor);
  EXPECT_EQ(u[4], 1.5 * m.density_floor * m.temperature_floor);
}

TEST(Floors, ResetCountAndClassifyRawNegatives) {
  // enforce_floors on four cells: a plain one (untouched), a negative density (reset to the floor at rest,
  // counted as a positivity failure, its mass deficit reported), a near-vacuum cell at the density floor
  // falling with T < 0 by a fraction of the floor's internal energy (the cold atmosphere's round-off:
  // counted apart), and a dense cell with T < 0 (a positivity failure of the scheme).
  continuum::Box b;
  b.global = b.size = b.ghost_size = {1, 1, 4};
  continuum::ModelParams m;
  const double nf = m.density_floor, Tf = m.temperature_floor;
  double u[4 * continuum::ndof] = {1.0,   0.0, 0.0, 0.0, 1.5,  // n = 1, T = 1 at rest
                                   -1e-7, 0.0, 0.0, 0.0, 1e-9, nf, 0.0, 0.0, -3.7e-8, 0.0, 0.5, 0.0, 0.0, 0.2, 0.0};
  const double kin2 = 0.5 * 3.7e-8 * 3.7e-8 / nf, kin3 = 0.5 * 0.2 * 0.2 / 0.5;
  u[2 * continuum::ndof + 4] = kin2 - 0.5 * 1.5 * nf * Tf;
  u[3 * continuum::ndof + 4] = kin3 - 1e-3;
  const continuum::FloorReport r = continuum::enforce_floors(b, m, u);
  EXPECT_EQ(r.density_cells, 1);
  EXPECT_EQ(r.temperature_cells, 2);
  EXPECT_EQ(r.negative_cells, 2);         // n < 0 in cell 1, T < 0 in the dense cell 3
  EXPECT_EQ(r.vacuum_negative_cells, 1);  // cell 2
  EXPECT_DOUBLE_EQ(r.mass_added.value(), nf + 1e-7);
  EXPECT_EQ(u[0], 1.0);
  EXPECT_EQ(u[4], 1.5);
  EXPECT_EQ(u[continuum::ndof], nf);
  EXPECT_EQ(u[continuum::ndof + 3], 0.0);
  // Floored temperatures: T = T_floor, the momentum kept. T is a difference E - kinetic of numbers up to
  // 5e4 times larger than the internal energy: round-off ~ulp(E) / (1.5 n T_f) < 1e-11 relative; 1e-6.
  for (int c : {2, 3}) {
    const double* U = u + c * continuum::ndof;
    const double T = (U[4] - 0.5 * U[3] * U[3] / U[0]) / (1.5 * U[0]);
    EXPECT_NEAR(T, Tf, 1e-6 * Tf) << c;
  }
  EXPECT_EQ(u[2 * continuum::ndof + 3], -3.7e-8);
}
