// Closures of the continuum model against tabulated values (physics.md §A.3, §A.4; validation.md B1,
// B4), the equivalent Jenkins-Savage/Richman forms computed independently here, their dilute limits
// and the sound speed against a numerical derivative of the equation of state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "continuum/kernels/closures.hpp"

using continuum::ClosureParams;
using continuum::Closures;

namespace {
constexpr double pi = 3.14159265358979323846;

Closures closures(double e = 0.7, double nu_c = 0.64) {
  ClosureParams p;
  p.restitution = e;
  p.nu_c = nu_c;
  p.nu_max = nu_c - 1e-6;  // far from the tabulated states
  return Closures(p);
}
}  // namespace

// physics.md §A.4 test values (quoted to 7 significant digits: relative tolerance 1e-6).
TEST(Closures, TorquatoRadialDistribution) {
  const Closures c64 = closures(0.7, 0.64), c65 = closures(0.7, 0.65);
  const struct {
    double nu, g;
  } t64[] = {{0.1, 1.303155}, {0.3, 2.478134}, {0.49, 5.691627}, {0.55, 9.486045}, {0.6, 21.343601}};
  for (auto r : t64) EXPECT_NEAR(c64.g0(r.nu), r.g, 1e-6 * r.g) << "nu = " << r.nu;
  EXPECT_NEAR(c65.g0(0.55), 9.106603, 1e-6 * 9.1);
  EXPECT_NEAR(c65.g0(0.6), 18.213206, 1e-6 * 18.2);
  // validation.md A3: Carnahan-Starling values below freezing.
  EXPECT_NEAR(c64.g0(0.05), 1.13719, 1e-5);
  EXPECT_NEAR(c64.g0(0.40), 3.70370, 1e-5);
  // Continuous at nu_f, divergent at nu_c.
  EXPECT_NEAR(c64.g0(0.49 - 1e-12), c64.g0(0.49), 1e-9);
  EXPECT_GT(closures(0.7, 0.64).g0(0.64 - 2e-6), 1e5);
}

TEST(Closures, DerivativeOfRadialDistributionMatchesFiniteDifference) {
  const Closures c = closures();
  for (double nu : {0.02, 0.2, 0.45, 0.52, 0.6}) {
    const double h = 1e-6;
    const double fd = (c.g0(nu + h) - c.g0(nu - h)) / (2 * h);  // O(h^2) ~ 1e-12 relative
    EXPECT_NEAR(c.dg0(nu), fd, 1e-7 * std::fabs(fd)) << "nu = " << nu;
  }
}

// physics.md §A.3 table (e = 0.7, T = 1, nu_c = 0.64); quoted to 6 decimals: tolerance half a unit of
// the last decimal (5e-7) plus round-off.
TEST(Closures, TabulatedCoefficients) {
  const Closures c = closures();
  const struct {
    double nu, n, G, p, mu, lam, kap, gam;
  } rows[] = {
      {0.05, 0.095493, 0.056860, 0.113954, 0.189433, 0.008169, 0.763155, 0.018748},
      {0.30, 0.572958, 0.743440, 2.021221, 0.725584, 0.640859, 3.029524, 1.470771},
      {0.50, 0.954930, 3.049086, 10.854582, 3.627479, 4.380612, 14.072007, 10.053505},
  };
  for (const auto& r : rows) {
    const double n = Closures::number_density(r.nu);
    const double tol = 5.01e-7;
    EXPECT_NEAR(n, r.n, tol);
    EXPECT_NEAR(c.G(r.nu), r.G, tol);
    EXPECT_NEAR(c.pressure(n, 1), r.p, tol);
    EXPECT_NEAR(c.shear_viscosity(n, 1), r.mu, tol);
    EXPECT_NEAR(c.bulk_viscosity(n, 1), r.lam, tol);
    EXPECT_NEAR(c.conductivity(n, 1), r.kap, tol);
    EXPECT_NEAR(c.cooling(n, 1), r.gam, tol);
    // evaluate() (the RHS's hot path) agrees with the individual functions to round-off.
    const auto k = c.evaluate(n, 1);
    EXPECT_NEAR(k.p, c.pressure(n, 1), 1e-14 * r.p);
    EXPECT_NEAR(k.mu, c.shear_viscosity(n, 1), 1e-14 * r.mu);
    EXPECT_NEAR(k.lambda, c.bulk_viscosity(n, 1), 1e-14 * r.lam);
    EXPECT_NEAR(k.kappa, c.conductivity(n, 1), 1e-14 * r.kap);
    EXPECT_NEAR(k.gamma, c.cooling(n, 1), 1e-14 * r.gam);
    const auto ks = c.evaluate_with_sound_speed(n, 1);
    EXPECT_NEAR(ks.mu, k.mu, 1e-14 * r.mu);
    EXPECT_NEAR(ks.c2, c.sound_speed2(n, 1), 1e-13 * ks.c2);
    double p, c2;
    c.eos(n, 1, p, c2);
    EXPECT_NEAR(p, k.p, 1e-14 * r.p);
    EXPECT_NEAR(c2, ks.c2, 1e-13 * c2);
  }
}

// The Jenkins-Savage/Richman forms with particle material density rho_p = 6/pi (physics.md §A.3 right
// column), written out independently here: identical to the G forms at any state.
TEST(Closures, EquivalentJenkinsRichmanForms) {
  const Closures c = closures();
  const double e = 0.7, eta = (1 + e) / 2, rp = 6 / pi;
  for (double nu : {0.01, 0.1, 0.33, 0.47, 0.55, 0.61})
    for (double T : {0.01, 0.7, 9.0}) {
      const double n = 6 * nu / pi, g0 = c.g0(nu), G = nu * g0, s = std::sqrt(T / pi);
      const double p = rp * nu * T * (1 + 4 * eta * nu * g0);
      const double mu = (8.0 / 5) * rp * nu * nu * g0 * s * (1 + (pi / 12) * std::pow(1 + 5 / (8 * G), 2));
      const double lam = (8.0 / 3) * rp * nu * nu * g0 * s;
      const double kap = 4 * rp * nu * nu * g0 * s * (1 + (9 * pi / 32) * std::pow(1 + 5 / (12 * G), 2));
      const double gam = (12 / std::sqrt(pi)) * (1 - e * e) * rp * nu * nu * g0 * std::pow(T, 1.5);
      const double rel = 1e-12;
      EXPECT_NEAR(c.pressure(n, T), p, rel * p);
      EXPECT_NEAR(c.shear_viscosity(n, T), mu, rel * mu);
      EXPECT_NEAR(c.bulk_viscosity(n, T), lam, rel * lam);
      EXPECT_NEAR(c.conductivity(n, T), kap, rel * kap);
      EXPECT_NEAR(c.cooling(n, T), gam, rel * gam);
    }
}

// validation.md B1: dilute limits.
TEST(Closures, DiluteLimits) {
  const Closures c = closures();
  const double T = 2.3, n = 1e-9;
  EXPECT_NEAR(c.shear_viscosity(n, T), (5.0 / 16) * std::sqrt(T / pi), 1e-7);
  EXPECT_NEAR(c.conductivity(n, T), (75.0 / 64) * std::sqrt(T / pi), 1e-7);
  const double zeta = c.cooling(n, T) / (1.5 * n * T);
  const double zeta0 = (4 * std::sqrt(pi) / 3) * (1 - 0.49) * n * std::sqrt(T);
  EXPECT_NEAR(zeta / zeta0, 1.0, 1e-7);
  EXPECT_NEAR(c.sound_speed2(n, T) / T, 5.0 / 3.0, 1e-7);
}

// validation.md B4: c^2 m/T at e = 1 with Carnahan-Starling (quoted to 4-5 digits), and in general
// c^2 = T [Z + nu Z' + (2/3) Z^2] with Z' from a numerical derivative of p/(nT).
TEST(Closures, SoundSpeed) {
  const Closures elastic = closures(1.0);
  const struct { double nu, c2; } rows[] = {{0.1, 3.7317}, {0.2, 8.5710}, {0.3, 20.773}, {0.4, 55.201}};
  for (auto r : rows) EXPECT_NEAR(elastic.sound_speed2(6 * r.nu / pi, 1.0), r.c2, 6e-5 * r.c2) << r.nu;
  const Closures c = closures(0.7);
  for (double nu : {0.05, 0.3, 0.48, 0.55, 0.6}) {
    const double n = 6 * nu / pi, T = 0.8, h = 1e-6;
    auto Z = [&](double x) { return c.pressure(6 * x / pi, T) / (6 * x / pi * T); };
    const double dZ = (Z(nu + h) - Z(nu - h)) / (2 * h);
    const double expect = T * (Z(nu) + nu * dZ + (2.0 / 3.0) * Z(nu) * Z(nu));
    EXPECT_NEAR(c.sound_speed2(n, T), expect, 1e-7 * expect) << nu;
  }
}

// Beyond nu_max, g0 continues along its tangent: continuous, C1, finite and still increasing (so the
// pressure keeps resisting compaction), with a finite sound speed.
TEST(Closures, TangentContinuationBeyondNuMax) {
  ClosureParams p;
  p.nu_max = 0.63;
  const Closures c(p);
  const double eps = 1e-9;
  EXPECT_NEAR(c.g0(0.63 + eps), c.g0(0.63 - eps), 1e-4);
  EXPECT_NEAR(c.dg0(0.63 + eps), c.dg0(0.63 - eps), 1e-3 * c.dg0(0.63));
  EXPECT_NEAR(c.g0(0.70), c.g0(0.63) + 0.07 * c.dg0(0.63), 1e-9 * c.g0(0.7));
  EXPECT_GT(c.pressure(6 * 0.66 / pi, 1.0), c.pressure(6 * 0.64 / pi, 1.0));
  EXPECT_TRUE(std::isfinite(c.sound_speed(6 * 0.9 / pi, 1.0)));
}

// The contact pressure (-cont_contact_pressure): p_c = P (nu - nu_s)^2 / (nu_c - nu)^5, computed here
// from the formula (P = 1e-4, nu_s = 0.5: at nu = 0.6, 1e-4 * 0.01 / 0.04^5 = 9.765625), zero at and
// below nu_s, its slope against a central difference (h = 1e-7: relative truncation ~1e-9, bound
// 1e-6), continued along its tangent beyond nu_max; d p_c / d n (contact_c2, the time step's part)
// and nothing else of the closures changes.
TEST(Closures, ContactPressure) {
  ClosureParams p;
  p.contact_pressure = 1e-4;
  p.contact_nu = 0.5;
  p.nu_max = 0.63;
  const Closures c(p), off{ClosureParams{}};
  EXPECT_NEAR(c.contact_pressure(0.6), 9.765625, 1e-12);
  for (double nu : {0.52, 0.55, 0.6, 0.62})
    EXPECT_NEAR(c.contact_pressure(nu), 1e-4 * std::pow(nu - 0.5, 2) / std::pow(0.64 - nu, 5),
                1e-13 * c.contact_pressure(nu));
  EXPECT_EQ(c.contact_pressure(0.5), 0.0);
  EXPECT_EQ(c.contact_pressure(0.3), 0.0);
  EXPECT_EQ(c.contact_slope(0.45), 0.0);
  EXPECT_EQ(off.contact_pressure(0.7), 0.0);
  for (double nu : {0.51, 0.58, 0.62}) {
    const double h = 1e-7, fd = (c.contact_pressure(nu + h) - c.contact_pressure(nu - h)) / (2 * h);
    EXPECT_NEAR(c.contact_slope(nu), fd, 1e-6 * fd) << nu;
  }
  const double eps = 1e-10;
  EXPECT_NEAR(c.contact_pressure(0.63 + eps), c.contact_pressure(0.63 - eps), 3 * eps * c.contact_slope(0.63));
  EXPECT_NEAR(c.contact_slope(0.63 + eps), c.contact_slope(0.63 - eps), 1e-6 * c.contact_slope(0.63));
  EXPECT_NEAR(c.contact_pressure(0.66), c.contact_pressure(0.63) + 0.03 * c.contact_slope(0.63),
              1e-12 * c.contact_pressure(0.66));
  EXPECT_EQ(c.contact_slope(0.7), c.contact_slope(0.64));
  const double n = 6 * 0.6 / pi, T = 0.3;
  EXPECT_NEAR(c.contact_c2(n), (pi / 6) * c.contact_slope(0.6), 1e-12 * c.contact_c2(n));  // nu(n) to rounding
  EXPECT_EQ(off.contact_c2(n), 0.0);
  // The kinetic-collisional pressure and its sound speed (the upwind fluxes' wave speed) are not changed.
  EXPECT_EQ(c.pressure(n, T), off.pressure(n, T));
  EXPECT_EQ(c.sound_speed2(n, T), off.sound_speed2(n, T));
}

// The dense-transport study option: mu, lambda, kappa take G at min(nu, nu_transport); the pressure,
// cooling and sound speed keep the full G; below nu_transport nothing changes.
TEST(Closures, TransportClippedAtNuTransport) {
  ClosureParams p;
  p.nu_transport = 0.55;
  const Closures c(p), full{ClosureParams{}};
  const double n = 6 * 0.6 / pi, nt = 6 * 0.55 / pi, T = 0.7;
  const double Gt = full.G(0.55), s = std::sqrt(T);
  EXPECT_NEAR(c.shear_viscosity(n, T),
              (5 * std::sqrt(pi) / 96) * n * s * (1 / Gt + 16.0 / 5 + (64.0 / 25) * (1 + 12 / pi) * Gt), 1e-12);
  EXPECT_NEAR(c.bulk_viscosity(n, T) / n, full.bulk_viscosity(nt, T) / nt, 1e-12);
  EXPECT_DOUBLE_EQ(c.pressure(n, T), full.pressure(n, T));
  EXPECT_DOUBLE_EQ(c.cooling(n, T), full.cooling(n, T));
  const auto k = c.evaluate(n, T), ks = c.evaluate_with_sound_speed(n, T);
  EXPECT_NEAR(k.mu, c.shear_viscosity(n, T), 1e-13);
  EXPECT_NEAR(ks.kappa, c.conductivity(n, T), 1e-12);
  EXPECT_DOUBLE_EQ(c.shear_viscosity(6 * 0.5 / pi, T), full.shear_viscosity(6 * 0.5 / pi, T));
}

// The transport-scale probe: mu, lambda, kappa and their kinetic parts scale by the factor (to 1 ulp:
// one extra product), everything else (p, gamma, c^2) is unchanged; the default 1 changes no bit.
TEST(Closures, TransportScaleMultipliesOnlyTheTransportCoefficients) {
  ClosureParams p;
  p.transport_scale = 0.85;
  const Closures c(p), full{ClosureParams{}};
  for (const double nu : {0.05, 0.3, 0.5, 0.62}) {
    const double n = 6 * nu / pi, T = 0.7;
    const auto a = c.evaluate_with_sound_speed(n, T), b = full.evaluate_with_sound_speed(n, T);
    EXPECT_NEAR(a.mu / b.mu, 0.85, 1e-15) << nu;
    EXPECT_NEAR(a.lambda / b.lambda, 0.85, 1e-15) << nu;
    EXPECT_NEAR(a.kappa / b.kappa, 0.85, 1e-15) << nu;
    EXPECT_NEAR(a.mu_kinetic / b.mu_kinetic, 0.85, 1e-15) << nu;
    EXPECT_NEAR(a.kappa_kinetic / b.kappa_kinetic, 0.85, 1e-15) << nu;
    EXPECT_EQ(a.p, b.p);
    EXPECT_EQ(a.gamma, b.gamma);
    EXPECT_EQ(a.c2, b.c2);
    const auto k = c.evaluate(n, T);
    EXPECT_EQ(k.mu, a.mu);
    EXPECT_EQ(k.kappa, a.kappa);
    EXPECT_NEAR(c.shear_viscosity(n, T), a.mu, 1e-13 * a.mu);
    EXPECT_NEAR(c.bulk_viscosity(n, T), a.lambda, 1e-13 * a.lambda);
    EXPECT_NEAR(c.conductivity(n, T), a.kappa, 1e-13 * a.kappa);
  }
}

// Inelastic wall: no loss for an elastic wall, (1 - e_w^2) n g0 T^{3/2} / sqrt(2 pi) otherwise.
TEST(Closures, WallDissipation) {
  const Closures c = closures();
  EXPECT_EQ(c.wall_dissipation(0.5, 2.0, 1.0), 0.0);
  const double n = 0.5, T = 2.0, nu = pi * n / 6;
  EXPECT_NEAR(c.wall_dissipation(n, T, 0.7), 0.51 * n * c.g0(nu) * std::pow(T, 1.5) / std::sqrt(2 * pi), 1e-14);
}

// ---- The thermal Bizon restitution law (RestitutionLaw::bizon_thermal) ----

TEST(Closures, RegularizedGammaPAgainstClosedForms) {
  // P(1, x) = 1 - e^-x, P(1/2, x) = erf(sqrt x), P(2, x) = 1 - (1 + x) e^-x: both branches (series below
  // x = a + 1, continued fraction above). The series and fraction are summed to 1e-16 relative; 1e-13
  // leaves room for the exp/log of the prefactor.
  for (double x : {1e-3, 0.1, 0.9, 1.4, 3.0, 10.0, 30.0, 200.0}) {
    EXPECT_NEAR(continuum::regularized_gamma_p(1.0, x), 1.0 - std::exp(-x), 1e-13) << x;
    EXPECT_NEAR(continuum::regularized_gamma_p(0.5, x), std::erf(std::sqrt(x)), 1e-13) << x;
    EXPECT_NEAR(continuum::regularized_gamma_p(2.0, x), 1.0 - (1.0 + x) * std::exp(-x), 1e-13) << x;
  }
  EXPECT_EQ(continuum::regularized_gamma_p(1.5, 0.0), 0.0);
}

namespace {
// The defining averages by composite Simpson quadrature in v (independent of the incomplete-gamma
// closed forms): weight v^p exp(-v^2/4T), the law's kink at v = 1 on a node.
double bizon_average(double e0, double T, int p, bool cooling) {
  auto e = [&](double v) { return v < 1 ? 1.0 - (1.0 - e0) * std::pow(v, 0.75) : e0; };
  auto f = [&](double v) {
    const double w = std::pow(v, p) * std::exp(-v * v / (4 * T));
    return cooling ? (1 - e(v) * e(v)) * w : (1 + e(v)) * w;
  };
  auto weight = [&](double v) { return std::pow(v, p) * std::exp(-v * v / (4 * T)); };
  const double vmax = 1.0 + 40.0 * std::sqrt(T);  // exp(-400) beyond
  auto simpson = [&](auto g, double a, double b) {
    const int m = 20000;
    const double h = (b - a) / m;
    double s = g(a) + g(b);
    for (int i = 1; i < m; ++i) s += (i % 2 ? 4.0 : 2.0) * g(a + i * h);
    return s * h / 3;
  };
  const double top = std::max(vmax, 1.0 + 1e-9);
  return (simpson(f, 0.0, 1.0) + simpson(f, 1.0, top)) / (simpson(weight, 0.0, 1.0) + simpson(weight, 1.0, top));
}
}  // namespace

TEST(Closures, ThermalRestitutionAveragesAgainstQuadrature) {
  // The closed forms in incomplete gamma functions against direct quadrature of their definitions, and
  // the closures' tabulated values (linear in u = (4T)^{1/8} on 4096 intervals: error h^2/8 max|f''|,
  // measured < 1e-7) against the closed forms, from the cold layer (T = 1e-4) to the hot gas (T = 30).
  // Simpson with 2 x 20000 intervals: the v^{3/4} cusp at v = 0 limits it to ~1e-9 here.
  const double e0 = 0.7;
  continuum::ClosureParams cp;
  cp.law = continuum::RestitutionLaw::bizon_thermal;
  const Closures th(cp), con{continuum::ClosureParams{}};
  for (double T : {1e-4, 1e-3, 0.01, 0.05, 0.25, 1.0, 4.0, 30.0}) {
    const double ope = continuum::ThermalRestitution::mean_one_plus_e(e0, T);
    const double ome2 = continuum::ThermalRestitution::mean_one_minus_e2(e0, T);
    EXPECT_NEAR(ope, bizon_average(e0, T, 2, false), 1e-8) << T;
    EXPECT_NEAR(ome2, bizon_average(e0, T, 3, true), 1e-8) << T;
    // p = nT(1 + 2<1+e>G) and gamma = (12/sqrt(pi)) <1-e^2> n T^{3/2} G through the closures.
    const double n = 0.6, G = con.G(Closures::solid_fraction(n));
    EXPECT_NEAR(th.pressure(n, T) / (n * T), 1.0 + 2.0 * ope * G, 1e-7) << T;
    EXPECT_NEAR(th.cooling(n, T) / ((12.0 / Closures::sqrt_pi) * n * T * std::sqrt(T) * G), ome2, 1e-7) << T;
    // The law is less dissipative than the constant e0 at every T (e(v) >= e0), the more so the colder.
    EXPECT_GT(ope, 1.0 + e0);
    EXPECT_LT(ome2, 1.0 - e0 * e0);
  }
  // Limits: cold -> elastic (2, 0); hot -> the constant law (only v > 1 collide: the v < 1 share of the
  // weight is ~ (4T)^{-3/2} / Gamma(3/2) = 1e-3 at T = 30... so compare at T = 1e4 with the closed form).
  EXPECT_NEAR(continuum::ThermalRestitution::mean_one_plus_e(e0, 1e-8), 2.0, 1e-3);
  EXPECT_NEAR(continuum::ThermalRestitution::mean_one_minus_e2(e0, 1e-8), 0.0, 2e-3);
  EXPECT_NEAR(continuum::ThermalRestitution::mean_one_plus_e(e0, 1e4), 1.0 + e0, 1e-5);
  EXPECT_NEAR(continuum::ThermalRestitution::mean_one_minus_e2(e0, 1e4), 1.0 - e0 * e0, 1e-5);
  // Elastic grains: the law is e = 1 at every speed, and the thermal closures are the constant ones.
  continuum::ClosureParams el = cp;
  el.restitution = 1.0;
  const Closures th1(el);
  continuum::ClosureParams el0;
  el0.restitution = 1.0;
  const Closures con1(el0);
  for (double T : {1e-3, 0.3, 7.0}) {
    EXPECT_EQ(th1.pressure(0.9, T), con1.pressure(0.9, T));
    EXPECT_EQ(th1.cooling(0.9, T), 0.0);
    EXPECT_EQ(th1.evaluate_with_sound_speed(0.9, T).c2, con1.evaluate_with_sound_speed(0.9, T).c2);
  }
}

TEST(Closures, ThermalRestitutionSoundSpeedIsTheAdiabaticOne) {
  // c^2 = (dp/dn)_T + (2/3) T [(dp/dT)_n / n]^2 with p(n, T) = n T (1 + 2<1+e>(T) G): against central
  // differences of the closures' own pressure (h = 1e-5 relative: truncation ~1e-10, round-off ~1e-11).
  // The table's derivative is that of its linear pieces (error ~ h_u f'' / 2 in d<1+e>/du, where
  // h_u = 5e-4), and the differences straddle a node only by chance: 2e-4 relative bounds both.
  continuum::ClosureParams cp;
  cp.law = continuum::RestitutionLaw::bizon_thermal;
  const Closures th(cp);
  for (double n : {0.1, 0.6, 1.0})
    for (double T : {3e-3, 0.05, 0.4, 3.0}) {
      const double hn = 1e-5 * n, hT = 1e-5 * T;
      const double dpdn = (th.pressure(n + hn, T) - th.pressure(n - hn, T)) / (2 * hn);
      const double dpdT = (th.pressure(n, T + hT) - th.pressure(n, T - hT)) / (2 * hT);
      const double want = dpdn + (2.0 / 3.0) * T * (dpdT / n) * (dpdT / n);
      EXPECT_NEAR(th.evaluate_with_sound_speed(n, T).c2 / want, 1.0, 2e-4) << n << " " << T;
    }
}

TEST(Closures, ThermalRestitutionAtNonPositiveTemperature) {
  // An unlimited MUSCL face (-cont_limiter none) can reconstruct T < 0; the law's table index then came
  // from sqrt of a negative number (NaN -> an index far outside the table: a crash in the kernel test
  // with the law). T <= 0 and NaN now take the T = 0 values (e = 1: <1+e> = 2, <1-e^2> = 0).
  continuum::ClosureParams cp;
  cp.law = continuum::RestitutionLaw::bizon_thermal;
  const Closures th(cp);
  const double n = 0.7, G = th.G(Closures::solid_fraction(n));
  for (double T : {-0.3, -1e-12, 0.0}) EXPECT_EQ(th.pressure(n, T), n * T * (1.0 + 4.0 * G)) << T;
  EXPECT_EQ(th.evaluate(n, 0.0).gamma, 0.0);              // (below 0, T^{3/2} is NaN with either law)
  EXPECT_TRUE(std::isnan(th.pressure(n, std::nan(""))));  // NaN stays NaN, but the lookup stays in the table
}
