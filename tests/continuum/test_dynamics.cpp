// Time-dependent verification of the continuum solver (validation.md B2-B5):
//  * conservation identities (B5): mass, momentum and energy to round-off in a periodic box (e = 1,
//    no gravity), the energy balance dE = -dt sum gamma dV of one Euler step (e < 1), and mass and
//    tangential momentum between walls;
//  * homogeneous cooling (B2): Haff's law with the model's own cooling rate, and the observed temporal
//    order of each time scheme;
//  * shear-mode decay in the cooling state (B3) against its closed form, and its O(dx^2) error;
//  * sound waves (B4): frequency of a standing wave against the model's adiabatic sound speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "continuum/kernels/closures.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "solver_fixtures.hpp"

using namespace cont_test;
using continuum::Closures;
using continuum::Limit;
using continuum::Scheme;

namespace {
constexpr double pi = 3.14159265358979323846;

// `steps` steps of exactly dt_max (cfl and the cooling fraction never win; no event is near).
void run_fixed(continuum::Solver& s, int steps) {
  for (int i = 0; i < steps; ++i) s.step(1e300, Limit::cycle_end);
}

continuum::SolverSettings fixed_dt(continuum::SolverSettings s, double dt, Scheme scheme) {
  s.scheme = scheme;
  s.cfl = 1e9;
  s.cooling_fraction = 1e9;
  s.dt_max = dt;
  s.dt_floor = 0;
  return s;
}

// A rough, non-symmetric state from Philox draws keyed by the global cell index.
Field rough_field(std::array<int, 3> cells, std::array<double, 3> dx) {
  return [=](double x, double y, double z) {
    const int i = int(x / dx[0]), j = int(y / dx[1]), k = int(z / dx[2]);
    const core::Philox rng(7, core::Stream::pattern_test);
    const auto u = rng.uniforms(std::uint64_t(i + cells[0] * (j + cells[1] * k)), 0);
    const auto v = rng.uniforms(std::uint64_t(i + cells[0] * (j + cells[1] * k)), 1);
    return Prim{0.3 + 0.4 * u[0], 0.5 * (u[1] - 0.5), 0.5 * (u[2] - 0.5), 0.5 * (u[3] - 0.5), 0.5 + v[0]};
  };
}

double rel(double a, double b, double scale) {
  return std::fabs(a - b) / scale;
}

}  // namespace

// B5: periodic box, e = 1, no gravity: every conserved total is constant to round-off (sum of ~500
// cells of O(1) values over 20 steps: a few 1e-15 relative; 1e-13 allows for the momenta's near-zero
// totals, scaled by the total mass).
TEST(Conservation, PeriodicBoxElasticConservesEverything) {
  const std::array<int, 3> cells{8, 8, 8};
  const std::array<double, 3> dx{1, 1, 1};
  for (auto flux : {continuum::FluxScheme::central, continuum::FluxScheme::muscl}) {
    auto s = box_settings(cells, dx, false);
    s.model.closures.restitution = 1.0;
    s.model.flux = flux;
    s.scheme = Scheme::ssp3;
    continuum::Solver solver(PETSC_COMM_SELF, s);
    set_field(solver, rough_field(cells, dx));
    const auto t0 = solver.totals();
    for (int n = 0; n < 20; ++n) solver.step(1e9, Limit::cycle_end);
    const auto t1 = solver.totals();
    EXPECT_LT(rel(t1.mass, t0.mass, t0.mass), 1e-14);
    for (int d = 0; d < 3; ++d) EXPECT_LT(rel(t1.momentum[d], t0.momentum[d], t0.mass), 1e-13) << d;
    EXPECT_LT(rel(t1.energy, t0.energy, t0.energy), 1e-13);
    EXPECT_GT(solver.time(), 0.0);
  }
}

// B5, e < 1: over one Euler step the total energy changes by exactly -dt sum(gamma) dV.
TEST(Conservation, EnergyLossIsTheCooling) {
  const std::array<int, 3> cells{6, 6, 6};
  const std::array<double, 3> dx{1, 1, 1};
  auto s = fixed_dt(box_settings(cells, dx, false), 0.01, Scheme::euler);
  s.model.closures.restitution = 0.7;
  continuum::Solver solver(PETSC_COMM_SELF, s);
  set_field(solver, rough_field(cells, dx));
  const Closures cl(s.model.closures);
  double loss = 0;
  for_owned(solver, [&](int, int, int, const double* U) {
    const auto w = continuum::to_primitive(U, s.model);
    loss += cl.cooling(w.n, w.T);
  });
  const auto t0 = solver.totals();
  solver.step(1e9, Limit::cycle_end);
  const auto t1 = solver.totals();
  EXPECT_NEAR(t1.energy - t0.energy, -0.01 * loss, 1e-13 * t0.energy);
}

// Between walls (free slip, adiabatic), no gravity, e = 1: mass, the tangential momenta and energy are
// conserved (the walls exert only normal stress and do no work in their own frame).
TEST(Conservation, WallsConserveMassTangentialMomentumAndEnergy) {
  const std::array<int, 3> cells{6, 5, 12};
  const std::array<double, 3> dx{1, 1, 0.5};
  auto s = box_settings(cells, dx, true);
  s.model.closures.restitution = 1.0;
  s.scheme = Scheme::ssp2;
  continuum::Solver solver(PETSC_COMM_SELF, s);
  set_field(solver, rough_field(cells, dx));
  const auto t0 = solver.totals();
  for (int n = 0; n < 20; ++n) solver.step(1e9, Limit::cycle_end);
  const auto t1 = solver.totals();
  EXPECT_LT(rel(t1.mass, t0.mass, t0.mass), 1e-14);
  EXPECT_LT(rel(t1.momentum[0], t0.momentum[0], t0.mass), 1e-13);
  EXPECT_LT(rel(t1.momentum[1], t0.momentum[1], t0.mass), 1e-13);
  EXPECT_LT(rel(t1.energy, t0.energy, t0.energy), 1e-13);
  // The normal momentum is not conserved: the walls push back.
  EXPECT_GT(std::fabs(t1.momentum[2] - t0.momentum[2]), 1e-6);
}

// The thermal Bizon law (-cont_restitution_law bizon_thermal): homogeneous cooling follows its own
// dT/dt = -(2/3) gamma(T) / n, gamma = (12/sqrt(pi)) <1 - e^2>(T) n T^{3/2} G with the closed-form
// average (integrated here by RK4 in 20000 steps: error ~1e-12), and cools slower than the constant
// law as T falls (e(v) -> 1 for slow collisions). SSP(9,3) at 400 steps to T ~ T0/4: time error ~1e-8;
// the table's interpolation error in <1 - e^2> (~1e-7 absolute) gives ~1e-7 in T: 1e-6 bounds both.
TEST(HomogeneousCooling, ThermalRestitutionFollowsItsOwnCoolingLaw) {
  const double nu = 0.2, n = 6 * nu / pi, T0 = 0.2;
  const Closures con(continuum::ClosureParams{});
  const double G = con.G(nu);
  const double t_end = 4 / (con.cooling(n, T0) / (1.5 * n * T0));  // 2 t0 of the constant law: T0/9 there
  auto rate = [&](double T) {
    return -(2.0 / 3.0) * (12.0 / Closures::sqrt_pi) * continuum::ThermalRestitution::mean_one_minus_e2(0.7, T) * T *
           std::sqrt(T) * G;
  };
  double T = T0;
  const int m = 20000;
  const double h = t_end / m;
  for (int i = 0; i < m; ++i) {
    const double k1 = rate(T), k2 = rate(T + 0.5 * h * k1), k3 = rate(T + 0.5 * h * k2), k4 = rate(T + h * k3);
    T += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const int steps = 400;
  auto s = fixed_dt(box_settings({3, 3, 3}, {1, 1, 1}, false), t_end / steps, Scheme::ssp3);
  s.model.closures.law = continuum::RestitutionLaw::bizon_thermal;
  continuum::Solver solver(PETSC_COMM_SELF, s);
  set_field(solver, [&](double, double, double) { return Prim{n, 0, 0, 0, T0}; });
  run_fixed(solver, steps);
  double got = 0;
  for_owned(solver, [&](int, int, int, const double* U) { got = continuum::to_primitive(U, s.model).T; });
  std::printf("  thermal law: T(t) %.10f, ODE %.10f (constant law: %.6f)\n", got, T, T0 / 9);
  EXPECT_NEAR(got / T, 1.0, 1e-6);
  EXPECT_GT(got, 1.3 * T0 / 9);  // measurably slower than Haff's law of the constant e0 (1.44x here)
}

// With e0 = 1 the thermal law is e = 1 at every speed: the run (reference RHS kernel, the law-aware
// time-step scan) equals the constant law's (vectorised kernel) bit for bit, walls, gravity and a rough
// state included: the law-aware paths do the constant law's operations.
TEST(HomogeneousCooling, ThermalRestitutionOfElasticGrainsIsTheConstantLaw) {
  const std::array<int, 3> cells{6, 5, 12};
  const std::array<double, 3> dx{1, 1, 0.5};
  std::vector<double> state[2];
  for (int law = 0; law < 2; ++law) {
    auto s = box_settings(cells, dx, true);
    s.model.closures.restitution = 1.0;
    s.model.closures.law = law ? continuum::RestitutionLaw::bizon_thermal : continuum::RestitutionLaw::constant;
    continuum::Solver solver(PETSC_COMM_SELF, s);
    set_field(solver, rough_field(cells, dx));
    for (int k = 0; k < 20; ++k) solver.step(1e9, Limit::cycle_end);
    for_owned(solver, [&](int, int, int, const double* U) { state[law].insert(state[law].end(), U, U + 5); });
  }
  ASSERT_EQ(state[0].size(), state[1].size());
  EXPECT_EQ(std::memcmp(state[0].data(), state[1].data(), sizeof(double) * state[0].size()), 0);
}

// B2: homogeneous cooling state, T(t) = T0 / (1 + t/t0)^2 with t0 = 2/zeta(T0), zeta = gamma/((3/2) n T)
// of the model's own closure. Each scheme's error at t = t0 (T = T0/4) falls with its order.
TEST(HomogeneousCooling, HaffLawAndTemporalOrder) {
  const double nu = 0.2, n = 6 * nu / pi, T0 = 1.0;
  const Closures cl(continuum::ClosureParams{});
  const double zeta0 = cl.cooling(n, T0) / (1.5 * n * T0);
  const double t0 = 2 / zeta0;
  const struct {
    Scheme scheme;
    int stages;  // 0: the scheme's own
    double order;
  } schemes[] = {{Scheme::euler, 0, 1},
                 {Scheme::ssp2, 0, 2},   // Heun
                 {Scheme::ssp3, 0, 3},   // SSP(9,3)
                 {Scheme::ssp2, 5, 2},   // SSP(5,2)
                 {Scheme::ssp3, 4, 3}};  // SSP(4,3)
  for (const auto& sc : schemes) {
    double err[2];
    for (int r = 0; r < 2; ++r) {
      const int steps = 40 << r;
      const double dt = t0 / steps;
      auto s = fixed_dt(box_settings({3, 3, 3}, {1, 1, 1}, false), dt, sc.scheme);
      s.stages = sc.stages;
      continuum::Solver solver(PETSC_COMM_SELF, s);
      set_field(solver, [&](double, double, double) { return Prim{n, 0, 0, 0, T0}; });
      run_fixed(solver, steps);
      double T = 0;
      for_owned(solver, [&](int, int, int, const double* U) { T = continuum::to_primitive(U, s.model).T; });
      err[r] = std::fabs(T - T0 / 4);
      // Haff: T(t0) = T0/4. With 40 steps to t0 the first-order error is a few percent (the local error
      // ~ (zeta dt)^2/2 per step summed over 40 steps), the SSP schemes' far less; 3% bounds all three.
      EXPECT_NEAR(T / (T0 / 4), 1.0, 0.03) << continuum::scheme_name(sc.scheme);
    }
    const double p = std::log2(err[0] / err[1]);
    const int st = continuum::stages_of(sc.scheme, sc.stages);
    std::printf("  Haff %-5s (%d stages) error %.3e -> %.3e, order %.3f\n", continuum::scheme_name(sc.scheme), st,
                err[0], err[1], p);
    EXPECT_NEAR(p, sc.order, 0.1) << continuum::scheme_name(sc.scheme) << " " << st;  // validation.md B2: k +- 0.05
                                                                                      // asymptotically
  }
}

// B3: u_x = U0 sin(k y) in the cooling state decays as U0 (1 + t/t0)^(-nu0 k^2 t0), nu0 = mu(T0)/n.
// Tolerance 0.5% on the exponent at 32 cells per wavelength; the error falls as dx^2 (32 -> 64).
TEST(HomogeneousCooling, ShearModeDecay) {
  const double nu = 0.1, n = 6 * nu / pi, T0 = 1.0, U0 = 1e-3;
  const Closures cl(continuum::ClosureParams{});
  const double zeta0 = cl.cooling(n, T0) / (1.5 * n * T0), t0 = 2 / zeta0;
  const double Ly = 16, k = 2 * pi / Ly;
  const double expo = cl.shear_viscosity(n, T0) / n * k * k * t0;
  double errs[2];
  for (int r = 0; r < 2; ++r) {
    const int ny = 32 << r;
    auto s = box_settings({3, ny, 3}, {0.5, Ly / ny, 0.5}, false);
    s.scheme = Scheme::ssp3;
    s.cfl = 0.2;
    continuum::Solver solver(PETSC_COMM_SELF, s);
    set_field(solver, [&](double, double y, double) { return Prim{n, U0 * std::sin(k * y), 0, 0, T0}; });
    const double t_end = t0;
    while (solver.time() < t_end) solver.step(t_end, Limit::cycle_end);
    double proj = 0;
    for_owned(solver, [&](int i, int j, int kk, const double* U) {
      if (i == 0 && kk == 0) proj += U[1] / U[0] * std::sin(k * (j + 0.5) * Ly / ny);
    });
    const double amp = 2 * proj / ny;
    const double measured = -std::log(amp / U0) / std::log(1 + t_end / t0);
    errs[r] = std::fabs(measured / expo - 1);
    std::printf("  shear mode ny = %d: exponent %.6f vs %.6f (rel. error %.2e)\n", ny, measured, expo, errs[r]);
  }
  EXPECT_LT(errs[0], 5e-3);
  EXPECT_GT(errs[0] / errs[1], 3.0);  // second order: ideally 4
}

// B4: a standing sound wave (e = 1, no gravity) oscillates at omega0 = c k_h with the model's adiabatic
// c (closures::sound_speed) and the central scheme's discrete wavenumber k_h = sin(k dx)/dx. The viscous
// damping rate is measured from the amplitude and removed (omega0^2 = omega_d^2 + Gamma^2).
// Tolerance 0.1% (validation.md B4) at 64 cells per wavelength.
namespace {
struct SoundResult {
  double c, measured, damping;
};
SoundResult sound_wave(continuum::FluxScheme flux) {
  const double nu = 0.2, n0 = 6 * nu / pi, T0 = 1.0, eps = 1e-4;
  const int nx = 64;
  const double dx = 1.0, L = nx * dx, k = 2 * pi / L;
  auto s = box_settings({nx, 3, 3}, {dx, 1, 1}, false);
  s.model.flux = flux;
  s.model.closures.restitution = 1.0;
  s.scheme = Scheme::ssp3;
  s.cfl = 0.1;
  const Closures cl(s.model.closures);
  const double c = cl.sound_speed(n0, T0);
  const double Z = cl.compressibility(n0);
  continuum::Solver solver(PETSC_COMM_SELF, s);
  // Isentropic perturbation: dT = (2/3) (p/n^2) dn.
  set_field(solver, [&](double x, double, double) {
    const double dn = eps * n0 * std::cos(k * x);
    return Prim{n0 + dn, 0, 0, 0, T0 + (2.0 / 3.0) * T0 * Z * dn / n0};
  });
  auto mode = [&]() {
    double a = 0;
    for_owned(solver, [&](int i, int j, int kk, const double* U) {
      if (j == 0 && kk == 0) a += (U[0] - n0) * std::cos(k * (i + 0.5) * dx);
    });
    return 2 * a / nx / (eps * n0);
  };
  const double kh = std::sin(k * dx) / dx;
  const double period = 2 * pi / (c * kh);
  std::vector<double> zeros, ext_t, ext_a;
  double prev_t = 0, prev_a = mode(), prev2_a = prev_a;
  while (solver.time() < 2.6 * period) {
    solver.step(1e9, Limit::cycle_end);
    const double t = solver.time(), a = mode();
    if ((prev_a > 0) != (a > 0)) zeros.push_back(prev_t + (t - prev_t) * prev_a / (prev_a - a));
    if (std::fabs(prev_a) > std::fabs(a) && std::fabs(prev_a) > std::fabs(prev2_a)) {
      ext_t.push_back(prev_t);
      ext_a.push_back(std::fabs(prev_a));
    }
    prev2_a = prev_a;
    prev_a = a;
    prev_t = t;
  }
  EXPECT_GE(zeros.size(), 4u);
  EXPECT_GE(ext_a.size(), 2u);
  if (zeros.size() < 2 || ext_a.size() < 2) return {c, 0, 0};
  const double half = (zeros.back() - zeros.front()) / double(zeros.size() - 1);
  const double omega_d = pi / half;
  const double damping = std::log(ext_a.front() / ext_a.back()) / (ext_t.back() - ext_t.front());
  const double omega0 = std::sqrt(omega_d * omega_d + damping * damping);
  std::printf("  sound (%s flux): c = %.6f, measured %.6f (damping %.3e, omega_d %.6f)\n",
              flux == continuum::FluxScheme::central ? "central" : "muscl", c, omega0 / kh, damping, omega_d);
  return {c, omega0 / kh, damping};
}
}  // namespace

TEST(SoundWaves, FrequencyMatchesSoundSpeed) {
  const auto r = sound_wave(continuum::FluxScheme::central);
  EXPECT_NEAR(r.measured / r.c, 1.0, 1e-3);
}

// The limited upwind flux (the layer runs' default) clips the slopes at the wave's extrema, which
// perturbs the phase slightly: the propagation speed must still hold to 0.5% at 64 cells per wavelength.
TEST(SoundWaves, MusclKeepsTheSoundSpeed) {
  const auto r = sound_wave(continuum::FluxScheme::muscl);
  EXPECT_NEAR(r.measured / r.c, 1.0, 5e-3);
}

// Rejected steps (Solver::step, -cont_step_retries): a forward-Euler step many times its stable size
// on a rough state leaves cells denser than space allows (n > 6/pi); the step is redone from the same
// state at half the size until it does not. What must hold: the step taken is the first halving whose
// result is admissible; its result is, bit for bit, that of a solver stepping that size directly (the
// state was put back exactly before each retry; any stale value would change bits); the halving before
// it was rightly rejected; and a retry budget that is too small stops the run with an error naming the
// option.
TEST(RejectedSteps, RedoneAtHalfTheStepFromTheSameState) {
  const std::array<int, 3> cells{8, 8, 8};
  const std::array<double, 3> dx{1, 1, 1};
  const double D = 16.0;  // ~100 times the advective limit of the rough state
  auto base = fixed_dt(box_settings(cells, dx, false), D, Scheme::euler);
  base.model.closures.restitution = 1.0;
  auto step_once = [&](double dt, int retries, continuum::StepChoice* choice = nullptr) {
    auto s = base;
    s.dt_max = dt;
    s.step_retries = retries;
    auto solver = std::make_unique<continuum::Solver>(PETSC_COMM_SELF, s);
    set_field(*solver, rough_field(cells, dx));
    const auto c = solver->step(1e300, Limit::cycle_end);
    if (choice) *choice = c;
    return solver;
  };
  auto inadmissible = [](const continuum::Solver& s) {
    std::size_t bad = 0;
    s.with_owned([&](const double* u) { bad = continuum::inadmissible_cells(s.box().owned_cells(), u); });
    return bad;
  };
  EXPECT_GT(inadmissible(*step_once(D, 0)), 0u) << "the full step must be inadmissible for this test to test";
  continuum::StepChoice c;
  const auto retried = step_once(D, 8, &c);
  const long long k = retried->rejected_steps();
  ASSERT_GE(k, 1);
  EXPECT_EQ(c.dt, std::ldexp(D, -int(k)));
  EXPECT_EQ(c.limit, Limit::retry);
  EXPECT_EQ(retried->policy().counts()[int(Limit::retry)], 1u);
  EXPECT_EQ(retried->policy().counts()[int(Limit::max_step)], 0u);
  EXPECT_EQ(retried->time(), c.dt);
  EXPECT_EQ(inadmissible(*retried), 0u);
  const auto direct = step_once(c.dt, 0);
  std::vector<double> a, b;
  retried->with_owned([&](const double* u) { a.assign(u, u + ndof * retried->box().owned_cells()); });
  direct->with_owned([&](const double* u) { b.assign(u, u + ndof * direct->box().owned_cells()); });
  EXPECT_EQ(a, b);
  EXPECT_GT(inadmissible(*step_once(2 * c.dt, 0)), 0u);
  try {
    step_once(D, int(k) - 1);
    ADD_FAILURE() << "too few retries must stop the run";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("-cont_step_retries"), std::string::npos) << e.what();
    // Without a contact pressure the message names the option that keeps a resting layer below close packing.
    EXPECT_NE(std::string(e.what()).find("-cont_contact_pressure"), std::string::npos) << e.what();
  }
  std::printf("rejected %lld times: dt %.4g -> %.4g\n", k, D, c.dt);
}
