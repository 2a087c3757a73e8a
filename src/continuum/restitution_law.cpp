// The thermal averages of the Bizon restitution law for the closures (kernels/closures.hpp,
// RestitutionLaw::bizon_thermal; docs/continuum.md "Restitution law").
//
// With the relative normal speed at contact v distributed as exp(-v^2 / 4T) (the normal component of
// the relative velocity of two Maxwellian grains, variance 2T), collisions at speed v happening at a
// rate proportional to v, the collisional momentum transfer (1 + e) v and the energy loss (1 - e^2) v^2:
//   <1 + e>     = int (1 + e(v)) v^2 f / int v^2 f,   <1 - e^2> = int (1 - e(v)^2) v^3 f / int v^3 f.
// With w = 1 - e = w0 v^{3/4} below v = 1 and w0 = 1 - e0 above, and
//   int_0^1 v^{p+q} f / int_0^inf v^p f = (4T)^{q/2} Gamma((p+q+1)/2) / Gamma((p+1)/2) P((p+q+1)/2, X),
// X = 1/(4T), P the regularised lower incomplete gamma function:
//   <1 + e>     = 2 - w0 [(4T)^{3/8} Gamma(15/8)/Gamma(3/2) P(15/8, X) + Q(3/2, X)],
//   <1 - e^2>   = 2 w0 (4T)^{3/8} Gamma(19/8) P(19/8, X) - w0^2 (4T)^{3/4} Gamma(11/4) P(11/4, X)
//                 + (2 w0 - w0^2) Q(2, X),   Q = 1 - P.
// Both tend to the constant law's 1 + e0 and 1 - e0^2 as T -> infinity and to 2 and 0 as T -> 0.
#include <cmath>
#include <limits>

#include "continuum/kernels/closures.hpp"

namespace continuum {

double regularized_gamma_p(double a, double x) {
  if (x <= 0) return 0.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = x^a e^-x / Gamma(a + 1) sum_k x^k / ((a + 1) ... (a + k)).
    double term = 1.0 / a, sum = term;
    for (int k = 1; k < 1000; ++k) {
      term *= x / (a + k);
      sum += term;
      if (term < sum * 1e-17) break;
    }
    return std::min(1.0, sum * std::exp(log_prefactor));
  }
  // Continued fraction for Q = x^a e^-x / Gamma(a) * 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...)),
  // evaluated by the modified Lentz method.
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int k = 1; k < 1000; ++k) {
    const double an = -k * (k - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_prefactor) * h);
}

double ThermalRestitution::mean_one_plus_e(double e0, double T) {
  const double w0 = 1.0 - e0, X = 1.0 / (4.0 * T);
  const double part =
      std::pow(4.0 * T, 0.375) * std::exp(std::lgamma(1.875) - std::lgamma(1.5)) * regularized_gamma_p(1.875, X);
  return 2.0 - w0 * (part + (1.0 - regularized_gamma_p(1.5, X)));
}

double ThermalRestitution::mean_one_minus_e2(double e0, double T) {
  const double w0 = 1.0 - e0, X = 1.0 / (4.0 * T);
  const double a = 2.0 * w0 * std::pow(4.0 * T, 0.375) * std::tgamma(2.375) * regularized_gamma_p(2.375, X);
  const double b = w0 * w0 * std::pow(4.0 * T, 0.75) * std::tgamma(2.75) * regularized_gamma_p(2.75, X);
  return a - b + (2.0 * w0 - w0 * w0) * (1.0 - regularized_gamma_p(2.0, X));
}

ThermalRestitution::ThermalRestitution(double e0)
    : m_e0(e0),
      m_u_top(std::pow(4.0 * T_top, 0.125)),
      m_inv_du(intervals / m_u_top),
      m_ope(intervals + 1),
      m_ome2(intervals + 1) {
  for (int i = 0; i <= intervals; ++i) {
    const double u = m_u_top * double(i) / intervals;
    const double T = std::pow(u, 8) / 4.0;
    m_ope[i] = i == 0 ? 2.0 : mean_one_plus_e(e0, T);
    m_ome2[i] = i == 0 ? 0.0 : mean_one_minus_e2(e0, T);
  }
  m_ope_p = m_ope.data();
  m_ome2_p = m_ome2.data();
}

}  // namespace continuum
