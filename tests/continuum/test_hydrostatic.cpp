// Hydrostatic layers (validation.md B6(a), the continuum side of the A8 bridge test): an elastic (e = 1)
// column between adiabatic, free-slip walls under constant gravity relaxes from a disturbed state to
// rest, and its rest state must be isothermal and follow the Carnahan-Starling hydrostatic profile
//   dp/dz = -n g,  p = n T Z(nu),  Z = 1 + 4 nu g0(nu),  g0 = (1 - nu/2)/(1 - nu)^3,  nu = pi n/6,
// with the column's own mass and (energy-conserving) temperature. The profile is integrated here
// independently of the solver (RK4 in z, shooting on the mass); the integrator itself is checked
// against validation.md's table (T = 1, N_L = 2: phi(sigma/2) = 0.28500, z_cm = 2.9589 sigma measured
// from the plate; the continuum's z = 0 is the plane of the particle centres at sigma/2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "solver_fixtures.hpp"
#include "support/hydrostatic.hpp"

using namespace cont_test;
using continuum::Limit;
using test_support::profile_of_mass;
using test_support::simpson;

namespace {
constexpr double pi = test_support::hs_pi;
}  // namespace

// The independent integrator against validation.md A8's [NUM] table (LDA, T = 1, N_L = 2; 5 digits).
TEST(Hydrostatic, ProfileIntegratorMatchesTheTable) {
  const double h = 1e-3, L = 30;
  const auto n = profile_of_mass(2.0, 1.0, 1.0, L, h);
  const double zcm = test_support::centre_of_mass(n, h) + 0.5;  // from the plate: + sigma/2
  std::printf("phi(0) = %.5f (table 0.28500), z_cm = %.4f (table 2.9589)\n", pi * n[0] / 6, zcm);
  EXPECT_NEAR(pi * n[0] / 6, 0.28500, 1e-5);  // the table's last digit
  EXPECT_NEAR(zcm, 2.9589, 1e-4);
}

namespace {

struct Relaxed {
  std::vector<double> n, T;  // cell values at the end
  double max_speed = 0;      // largest |u_z| at the end
};

// An elastic column of height L between adiabatic free-slip walls (D_max = 10 caps mu/n and kappa/n
// in the dilute top; the rest state does not depend on it).
continuum::SolverSettings column(double dz, double L, continuum::FluxScheme flux, bool face_work,
                                 bool hydrostatic = false) {
  auto s = box_settings({1, 1, int(std::lround(L / dz))}, {1, 1, dz}, true);
  s.model.closures.restitution = 1.0;
  s.model.flux = flux;
  s.model.gravity_work =
      face_work ? continuum::ModelParams::GravityWork::face : continuum::ModelParams::GravityWork::cell;
  s.model.diffusivity_max = 10;
  s.model.hydrostatic_reconstruction = hydrostatic;
  s.gravity = 1.0;
  s.cfl = 0.8;
  s.dt_floor = 0;
  return s;
}

// Mass 2 (N_L = 2) at T = 1, started from its hydrostatic profile with a disturbance: a sound wave,
// u_z = 0.05 sin(pi z / L), and 10 % more density in the lower half than the profile, T uniform.
void set_disturbed(continuum::Solver& solver, double L) {
  const double h = 1e-3;
  const auto n0 = profile_of_mass(2.0, 1.0, 1.0, L, h);
  set_field(solver, [&](double, double, double z) {
    const double n = n0[std::size_t(std::lround(z / h))] * (z < 0.5 * L ? 1.1 : 1.0);
    return Prim{n, 0, 0, 0.05 * std::sin(pi * z / L), 1.0};
  });
}

// The disturbed column run to t_end.
Relaxed relax(double dz, double L, double t_end, continuum::FluxScheme flux, bool face_work) {
  continuum::Solver solver(PETSC_COMM_SELF, column(dz, L, flux, face_work));
  set_disturbed(solver, L);
  while (solver.time() < t_end) solver.step(t_end, Limit::cycle_end);
  Relaxed r;
  for_owned(solver, [&](int, int, int, const double* U) {
    const double n = U[0], uz = U[3] / n;
    r.n.push_back(n);
    r.T.push_back((2.0 / 3.0) * (U[4] / n - 0.5 * uz * uz));
    if (n > 1e-3) r.max_speed = std::max(r.max_speed, std::fabs(uz));
  });
  return r;
}

// The relaxed column against the exact profile of its own mass and mass-weighted mean temperature:
// the exact cell averages (Simpson, 64 samples per cell) and the temperature range where n > 1e-3.
struct Profile {
  double Tbar = 0, Tmin = 1e300, Tmax = 0;
  std::vector<double> avg;
};
Profile against_profile(const std::vector<double>& n, const std::vector<double>& T, double dz, double L) {
  Profile p;
  double mass = 0, Tn = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    mass += n[k] * dz, Tn += n[k] * T[k] * dz;
    if (n[k] > 1e-3) p.Tmax = std::max(p.Tmax, T[k]), p.Tmin = std::min(p.Tmin, T[k]);
  }
  p.Tbar = Tn / mass;
  const int sub = 64;
  const double h = dz / sub;
  const auto ex = profile_of_mass(mass, p.Tbar, 1.0, L, h);
  p.avg.resize(n.size());
  for (std::size_t k = 0; k < n.size(); ++k) p.avg[k] = simpson(ex, h, int(k) * sub, int(k + 1) * sub) / dz;
  return p;
}

}  // namespace

// B6(a). Central fluxes (the verification default), face gravity work. Measured (t = 200, L = 16σ):
// T spread 7e-7 (Δz = 0.25) and 2e-7 (0.125); the density of each pair of neighbouring cells, averaged,
// within 3.5e-4 and 1.0e-4 (relative to n(0)) of the exact cell averages; each cell on its own carries an odd-even
// zigzag of amplitude 0.049 Δz n(0) (1.2e-2 and 6.2e-3): the central z balance p_{k+1} - p_{k-1} =
// -2 Δz g n_k decouples odd and even cells, and the mirror wall (face pressure p_0 instead of
// p_0 + g n_0 Δz/2) offsets one against the other. The bounds: 1e-5 on the T spread; the pair averages
// within 0.01 Δz² (measured 3.5e-4 and 1.0e-4: 0.0056 and 0.0067 Δz²) and second order; the zigzag below
// 0.06 Δz n(0) and falling with Δz (first order, the property documented in docs/continuum.md
// "Hydrostatic layers").
TEST(Hydrostatic, ElasticColumnRelaxesToTheIsothermalHydrostaticProfile) {
  const double L = 16;
  double zigzag_prev = 0, pair_prev = 0;
  for (double dz : {0.25, 0.125}) {
    const Relaxed r = relax(dz, L, 200.0, continuum::FluxScheme::central, true);
    const Profile pr = against_profile(r.n, r.T, dz, L);
    const double Tbar = pr.Tbar, Tmax = pr.Tmax, Tmin = pr.Tmin;
    const std::vector<double>& avg = pr.avg;
    double pair_err = 0, zigzag = 0;
    for (std::size_t k = 0; k + 1 < r.n.size(); k += 2) {
      pair_err = std::max(pair_err, std::fabs(0.5 * (r.n[k] + r.n[k + 1]) - 0.5 * (avg[k] + avg[k + 1])));
      zigzag = std::max(zigzag, 0.5 * std::fabs((r.n[k] - avg[k]) - (r.n[k + 1] - avg[k + 1])));
    }
    pair_err /= avg[0], zigzag /= avg[0];
    std::printf(
        "dz %.3f: Tbar %.6f, T spread %.2e, |u_z| max %.2e, pair-averaged n error %.2e, zigzag %.2e = %.3f dz\n", dz,
        Tbar, (Tmax - Tmin) / Tbar, r.max_speed, pair_err, zigzag, zigzag / dz);
    EXPECT_LT((Tmax - Tmin) / Tbar, 1e-5) << dz;
    EXPECT_LT(pair_err, 0.01 * dz * dz) << dz;
    EXPECT_LT(zigzag, 0.06 * dz) << dz;
    if (zigzag_prev > 0) {
      EXPECT_LT(zigzag, 0.6 * zigzag_prev);
      EXPECT_LT(pair_err, pair_prev / 2.5);  // second order in the pair averages (measured 3.4x per halving)
    }
    zigzag_prev = zigzag, pair_prev = pair_err;
  }
}

namespace {
// Total energy with the potential energy of the plate-frame gravity: sum of E + n g z over the cells.
double total_energy(const continuum::Solver& solver, double g) {
  const auto& st = solver.settings();
  double e = 0;
  for_owned(solver, [&](int i, int j, int k, const double* U) { e += U[4] + U[0] * g * centre(st, i, j, k)[2]; });
  return e * st.cell_volume();
}
}  // namespace

// The gravity work (the bug -cont_gravity_work face fixes, at a price: docs/continuum.md): with the work
// taken from the cell's n u_z (-cont_gravity_work cell, the default),
// a flux with dissipation on the density (Rusanov, MUSCL-Rusanov: the default muscl_z across z faces)
// moves mass by its face fluxes but charges gravity's work by the cells' momenta, so a stratified layer
// gains or loses energy that no physics supplies: the elastic column above heated by 4 % in T per 100
// time units at Δz = 0.25 (muscl_z). With the work from the mean mass flux of the cell's z faces, E + n g z
// is conserved to round-off (every RK stage is a sum of face-flux differences and these sources).
// 2000 steps of the disturbed elastic column, muscl_z: face work conserves to 1e-12 relative (round-off
// of ~2000 steps of sums over 128 cells); the cell work drifts by more than 1e-5 (measured 5.7e-5).
TEST(Hydrostatic, FaceGravityWorkConservesEnergyWithPotential) {
  double drift[2] = {0, 0};
  for (int face = 0; face < 2; ++face) {
    const double L = 16;
    continuum::Solver solver(PETSC_COMM_SELF, column(0.125, L, continuum::FluxScheme::muscl_z, face == 1));
    set_disturbed(solver, L);
    const double e0 = total_energy(solver, 1.0);
    for (int n = 0; n < 2000; ++n) solver.step(1e300, Limit::cycle_end);
    drift[face] = std::fabs(total_energy(solver, 1.0) / e0 - 1.0);
    std::printf("gravity work %s: relative change of E + n g z over 2000 steps (t = %.2f): %.3e\n",
                face ? "face" : "cell", solver.time(), drift[face]);
  }
  EXPECT_LT(drift[1], 1e-12);
  EXPECT_GT(drift[0], 1e-5);
}

// The well-balanced z faces (-cont_hydrostatic_reconstruction) under muscl_z, the default flux: the
// elastic column relaxes to rest in the scheme's discrete equilibrium, p_{k+1} - p_k = -g dz (n_k +
// n_{k+1})/2 at uniform T, where every flux but the pressure vanishes. Without it (above, "Hydrostatic
// layers"): a steady spurious current |u_z| 8.4e-3 (dz = 0.25), the cell gravity work heating the column
// by 4 % per 100 time units, and a 1 % density error at the wall. Measured with it (t = 200, dz = 0.25 /
// 0.125): |u_z| 8.0e-9 / 7.3e-9 (the disturbance's last sound waves, still decaying), T spread 1e-9,
// mean T change from t = 100 to 200 9.9e-8 / 9.1e-8 (with the cell gravity work), every cell's density
// within 0.0045 dz^2 n(0) of the exact cell average (2.8e-4 / 7.0e-5: second order cell by cell, no
// zigzag), the wall cell 1.2e-4 / 3.0e-5. Bounds: |u_z| < 1e-6, |T change| < 1e-6, T spread < 1e-6,
// cell error < 0.01 dz^2 n(0) and falling more than 3x per halving of dz.
TEST(Hydrostatic, WellBalancedFacesKeepTheColumnAtRest) {
  const double L = 16;
  double err_prev = 0;
  for (double dz : {0.25, 0.125}) {
    continuum::Solver solver(PETSC_COMM_SELF, column(dz, L, continuum::FluxScheme::muscl_z, false, true));
    set_disturbed(solver, L);
    while (solver.time() < 100.0) solver.step(100.0, Limit::cycle_end);
    auto mean_T = [&]() {
      double m = 0, mt = 0;
      for_owned(solver, [&](int, int, int, const double* U) {
        const double n = U[0], uz = U[3] / n;
        m += n, mt += n * (2.0 / 3.0) * (U[4] / n - 0.5 * uz * uz);
      });
      return mt / m;
    };
    const double t100 = mean_T();
    while (solver.time() < 200.0) solver.step(200.0, Limit::cycle_end);
    const double rise = mean_T() / t100 - 1.0;
    std::vector<double> n, T;
    double max_speed = 0;
    for_owned(solver, [&](int, int, int, const double* U) {
      const double uz = U[3] / U[0];
      n.push_back(U[0]);
      T.push_back((2.0 / 3.0) * (U[4] / U[0] - 0.5 * uz * uz));
      if (U[0] > 1e-3) max_speed = std::max(max_speed, std::fabs(uz));
    });
    const Profile pr = against_profile(n, T, dz, L);
    const double Tbar = pr.Tbar, Tmax = pr.Tmax, Tmin = pr.Tmin;
    double err = 0;
    for (std::size_t k = 0; k < n.size(); ++k) err = std::max(err, std::fabs(n[k] - pr.avg[k]));
    err /= n[0];
    const double wall = (n[0] - pr.avg[0]) / pr.avg[0];
    std::printf(
        "well-balanced dz %.3f: |u_z| max %.2e, T spread %.2e, mean T change t = 100..200 %.2e, "
        "cell density error %.2e n(0) = %.4f dz^2, wall cell %.2e\n",
        dz, max_speed, (Tmax - Tmin) / Tbar, rise, err, err / (dz * dz), wall);
    EXPECT_LT(max_speed, 1e-6) << dz;
    EXPECT_LT(std::fabs(rise), 1e-6) << dz;
    EXPECT_LT((Tmax - Tmin) / Tbar, 1e-6) << dz;
    EXPECT_LT(err, 0.01 * dz * dz) << dz;
    if (err_prev > 0) {
      EXPECT_LT(err, err_prev / 3) << dz;
    }
    err_prev = err;
  }
}

// The contact pressure (-cont_contact_pressure, docs/continuum.md "Contact pressure") carries a cold
// layer: an inelastic column (e = 0.7, mass 3 per unit area, from a uniform slab at T = 1, muscl_z)
// cools onto the plate, where the kinetic pressure n T Z nearly vanishes with T. With p_c = 1e-4 (nu -
// 0.5)^2 / (0.64 - nu)^5 it settles (by t ~ 20; t = 200 here) at the solid fraction where p_c carries
// the weight: summed over the column, the central contact force with the mirrored wall ghost is exactly
// the first cell's p_c (the sum of (p_{k+1} - p_{k-1}) / 2 telescopes to -p_0), so p_c(first cell) plus
// what the wall face carries must be the weight, 3 g. The wall face carries the kinetic pressure and,
// because muscl_z is not well balanced (a steady spurious current, "Hydrostatic layers": here |u_z|
// ~3e-3 in the first cell and 0.15 in the free surface's skin), a Rusanov and a viscous term of the
// first cell's velocity: measured p_c + p_kin = 2.956 (1.5 % short), bound 3 %. No cell goes past
// nu_c (measured largest nu 0.591). Without it the same column compacts past close packing (g0 on its
// tangent beyond nu_max: as T -> 0 only nu can grow; measured nu 0.96 at t = 40, and a solid fraction
// above 1, a rejected step, by t ~ 46).
TEST(Hydrostatic, ContactPressureCarriesASettledColdLayer) {
  const double L = 16, dz = 0.25, mass = 3.0;
  double nu_top[2] = {0, 0};
  for (int on : {1, 0}) {
    auto s = column(dz, L, continuum::FluxScheme::muscl_z, false);
    s.model.closures.restitution = 0.7;
    s.model.closures.contact_pressure = on ? 1e-4 : 0.0;
    continuum::Solver solver(PETSC_COMM_SELF, s);
    set_field(solver, [&](double, double, double z) { return Prim{z < mass ? 1.0 : 1e-9, 0, 0, 0, 1.0}; });
    const double t_end = on ? 200.0 : 40.0;
    while (solver.time() < t_end) solver.step(t_end, Limit::cycle_end);
    double weight = 0, nu0 = 0, p_kin0 = 0, max_speed = 0, Tmax = 0;
    const continuum::Closures& cl = solver.kernel().closures();
    for_owned(solver, [&](int, int, int k, const double* U) {
      const double n = U[0], uz = U[3] / n, T = (2.0 / 3.0) * (U[4] / n - 0.5 * uz * uz);
      weight += n * dz;
      nu_top[on] = std::max(nu_top[on], continuum::Closures::solid_fraction(n));
      if (n > 1e-3) max_speed = std::max(max_speed, std::fabs(uz)), Tmax = std::max(Tmax, T);
      if (k == 0) nu0 = continuum::Closures::solid_fraction(n), p_kin0 = cl.pressure(n, T);
    });
    const double pc0 = cl.contact_pressure(nu0);
    std::printf(
        "contact pressure %s: largest nu %.4f, first cell nu %.4f, p_c %.5f + p_kin %.2e against the weight "
        "%.5f; |u_z| max %.2e, T max %.2e\n",
        on ? "on " : "off", nu_top[on], nu0, pc0, p_kin0, weight, max_speed, Tmax);
    if (on) {
      EXPECT_NEAR(pc0 + p_kin0, weight, 0.03 * weight);
      EXPECT_LT(nu_top[on], 0.64);
    }
  }
  EXPECT_GT(nu_top[0], 0.64);
}
