// Closures of the continuum model against tabulated values (physics.md §A.3, §A.4; validation.md B1,
// B4), the equivalent Jenkins-Savage/Richman forms computed independently here, their dilute limits
// and the sound speed against a numerical derivative of the equation of state.
#include <gtest/gtest.h>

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
