#pragma once
// The local-density (hydrostatic) profile of an elastic hard-sphere layer under gravity (validation.md
// A8, B6(a)), integrated independently of the solvers for the tests that compare with it (MD and
// continuum): dp/dz = -n g with p = n T Z(nu), Z = 1 + 4 nu g0(nu) (Carnahan-Starling), nu = pi n/6, by RK4
// in z, and the profile of a given mass by shooting on n(0). z = 0 is the plane of the lowest particle
// centres (sigma/2 above an MD plate; the continuum's wall).
#include <cmath>
#include <vector>

namespace test_support {

inline constexpr double hs_pi = 3.14159265358979323846;

// Carnahan-Starling contact value of the pair distribution at solid fraction nu.
inline double carnahan_starling_g0(double nu) {
  return (1.0 - 0.5 * nu) / std::pow(1.0 - nu, 3);
}

inline double cs_pressure(double n, double T) {  // elastic Enskog-CS pressure (physics.md A.3 with e = 1)
  const double nu = hs_pi * n / 6.0;
  return n * T * (1.0 + 4.0 * nu * carnahan_starling_g0(nu));
}

// n(z) on [0, L] with n(0) = n0: dn/dz = -n g / (dp/dn)_T, RK4 with step h; returns samples at z = i h.
inline std::vector<double> profile(double n0, double T, double g, double L, double h) {
  auto rate = [&](double n) {
    const double dn = 1e-6 * n;
    const double dpdn = (cs_pressure(n + dn, T) - cs_pressure(n - dn, T)) / (2 * dn);
    return -n * g / dpdn;
  };
  const int m = int(std::lround(L / h));
  std::vector<double> n(m + 1);
  n[0] = n0;
  for (int i = 0; i < m; ++i) {
    const double k1 = rate(n[i]), k2 = rate(n[i] + 0.5 * h * k1), k3 = rate(n[i] + 0.5 * h * k2),
                 k4 = rate(n[i] + h * k3);
    n[i + 1] = n[i] + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
  }
  return n;
}

inline double simpson(const std::vector<double>& f, double h, int i0, int i1) {  // over samples i0..i1 (even count)
  double s = f[i0] + f[i1];
  for (int i = i0 + 1; i < i1; ++i) s += (i - i0) % 2 ? 4 * f[i] : 2 * f[i];
  return s * h / 3.0;
}

// The hydrostatic profile of mass M (per unit area) on [0, L] at temperature T: n(0) by bisection.
inline std::vector<double> profile_of_mass(double M, double T, double g, double L, double h) {
  double lo = 1e-6, hi = 0.9 * 6.0 / hs_pi * 0.49;  // nu(0) below freezing (the CS branch)
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    const auto n = profile(mid, T, g, L, h);
    (simpson(n, h, 0, int(n.size()) - 1) < M ? lo : hi) = mid;
  }
  return profile(0.5 * (lo + hi), T, g, L, h);
}

// Centre-of-mass height of a sampled profile n(z_i = i h) above its z = 0 plane.
inline double centre_of_mass(const std::vector<double>& n, double h) {
  std::vector<double> zn(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) zn[i] = double(i) * h * n[i];
  const int last = int(n.size()) - 1;
  return simpson(zn, h, 0, last) / simpson(n, h, 0, last);
}

}  // namespace test_support
