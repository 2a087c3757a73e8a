#include "md/plate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "core/error.hpp"

namespace md {

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

// Bracket [lo, hi] is converged when it holds no more than a few doubles.
bool converged(double lo, double hi) {
  return hi - lo <= 4.0 * eps * std::max(1.0, std::fabs(lo));
}

// Root of a monotone function f on [lo, hi] with f(lo) = flo != 0 and sign(f(hi)) != sign(flo); fdf(t)
// returns {f(t), f'(t)}. Newton from the end of the bracket on the flo side, with bisection whenever
// Newton leaves the bracket or fails to halve it. Returns the end of the final bracket on the flo side.
// f and f' of the plate come from one sincos of the phase, and f(lo), f'(lo) are kept from the point
// that became lo: the same values as evaluating them afresh each iteration (as this function did
// before), with fewer trigonometric calls (perf: sin and cos 9.6 % of an MD run, 7.6 % with this).
template <class FDF>
double bracketed_root(FDF fdf, double lo, double hi, double flo, double dlo) {
  const bool pos = flo > 0;
  for (int it = 0; it < 200 && !converged(lo, hi); ++it) {
    const double width = hi - lo;
    double x = (dlo != 0) ? lo - flo / dlo : 0.5 * (lo + hi);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    auto fx = fdf(x);
    if (fx.first == 0) return x;
    if ((fx.first > 0) == pos) {
      lo = x;
      flo = fx.first;
      dlo = fx.second;
    } else {
      hi = x;
    }
    if (hi - lo > 0.5 * width) {  // Newton was slow: bisect once more
      x = 0.5 * (lo + hi);
      fx = fdf(x);
      if (fx.first == 0) return x;
      if ((fx.first > 0) == pos) {
        lo = x;
        flo = fx.first;
        dlo = fx.second;
      } else {
        hi = x;
      }
    }
  }
  return lo;
}

}  // namespace

Plate::Plate(PlateMotion motion, double amplitude, double omega, double base)
    : m_motion(motion), m_amp(amplitude), m_omega(omega), m_base(base) {
  if (motion == PlateMotion::sinusoidal) {
    if (!(omega > 0) || !(amplitude >= 0)) throw core::Error("md: the sinusoidal plate needs omega > 0, A >= 0");
    m_period = 2.0 * std::numbers::pi / omega;
  }
}

double Plate::phase(double t) const {
  const double k = std::floor(t / m_period);
  double s = t - k * m_period;
  if (s < 0) s = 0;
  return m_omega * s;
}

double Plate::next_at_phase(double theta, double after) const {
  double t = std::floor(after / m_period) * m_period + theta / m_omega;
  if (!(t > after)) t += m_period;
  return t;
}

double Plate::z(double t) const {
  return m_motion == PlateMotion::fixed ? m_base : m_amp * (1.0 + std::sin(phase(t)));
}
double Plate::v(double t) const {
  return m_motion == PlateMotion::fixed ? 0.0 : m_amp * m_omega * std::cos(phase(t));
}
double Plate::a(double t) const {
  return m_motion == PlateMotion::fixed ? 0.0 : -m_amp * m_omega * m_omega * std::sin(phase(t));
}

double Plate::first_contact(double z0, double vz, double t0, double g, double r) const {
  if (!(g > 0)) throw core::Error("md: a plate needs gravity (g > 0)", false);
  return m_motion == PlateMotion::fixed ? contact_fixed(z0, vz, t0, g, r) : contact_sinusoidal(z0, vz, t0, g, r);
}

double Plate::contact_fixed(double z0, double vz, double t0, double g, double r) const {
  const double h0 = z0 - r - m_base;  // height above the contact level
  if (h0 <= 0 && vz <= 0) return t0;  // at or below the plate and approaching: now
  const double q = vz * vz + 2.0 * g * h0;
  const double sq = std::sqrt(std::max(q, 0.0));
  // Later root of h0 + vz tau - g tau^2/2 = 0, in the form without cancellation.
  const double tau = (vz >= 0) ? (vz + sq) / g : 2.0 * h0 / (sq - vz);
  return t0 + std::max(tau, 0.0);
}

double Plate::contact_sinusoidal(double z0, double vz, double t0, double g, double r) const {
  const double A = m_amp, w = m_omega;
  // h = z - r - z_p and its first two derivatives at t, from one sincos of the phase.
  auto derivs = [&](double t) {
    const double tau = t - t0;
    double sn, cs;
    sincos(phase(t), &sn, &cs);
    return std::array<double, 3>{(z0 + vz * tau - 0.5 * g * tau * tau) - r - A * (1.0 + sn),
                                 (vz - g * tau) - A * w * cs, -g + A * w * w * sn};
  };
  auto h = [&](double t) { return derivs(t)[0]; };
  auto dh = [&](double t) { return derivs(t)[1]; };
  auto h_dh = [&](double t) {
    const auto d = derivs(t);
    return std::pair<double, double>(d[0], d[1]);
  };
  auto dh_d2h = [&](double t) {
    const auto d = derivs(t);
    return std::pair<double, double>(d[1], d[2]);
  };

  // Latest possible contact: the particle's centre reaches r above z = 0 (the plate's lowest point).
  const double hz = z0 - r;
  const double q = vz * vz + 2.0 * g * std::max(hz, 0.0);
  const double t_end = t0 + (vz + std::sqrt(q)) / g;

  // Curvature pieces. gamma <= 1: h is concave everywhere (one piece).
  const double gamma = A * w * w / g;
  const bool split = gamma > 1.0;
  const double s1 = split ? std::asin(1.0 / gamma) / w : 0.0;   // start of the convex part
  const double s2 = split ? (std::numbers::pi / w - s1) : 0.0;  // end of the convex part
  double k = std::floor(t0 / m_period);
  // Breakpoints k T + s1 (convex starts), k T + s2 (concave starts); find the first one after t0.
  int which = 0;  // 0: next breakpoint is k T + s1, 1: k T + s2
  bool convex = false;
  if (split) {
    const double s = t0 - k * m_period;
    if (s < s1) {
      which = 0;
      convex = false;
    } else if (s < s2) {
      which = 1;
      convex = true;
    } else {
      which = 0;
      k += 1;
      convex = false;
    }
  }

  double a = t0;
  for (int piece = 0; piece < 100000 && a < t_end; ++piece) {
    double b = t_end;
    if (split) {
      const double bp = k * m_period + (which == 0 ? s1 : s2);
      if (bp < b) b = bp;
    }
    if (b > a) {
      // Monotone sub-pieces of [a, b]: h' increasing if convex, decreasing if concave.
      // h and h' at both ends (one sincos each; h there is used below when an end bounds a sub-piece).
      const auto [ha, da] = h_dh(a);
      const auto [hb, db] = h_dh(b);
      double cuts[3] = {a, b, b};
      int n = 2;
      if ((convex && da < 0 && db > 0) || (!convex && da > 0 && db < 0)) {
        const double m = bracketed_root(dh_d2h, a, b, da, dh_d2h(a).second);
        cuts[1] = m;
        cuts[2] = b;
        n = 3;
      }
      for (int s = 0; s + 1 < n; ++s) {
        const double p = cuts[s], qq = cuts[s + 1];
        const double dmid = dh(0.5 * (p + qq));
        if (dmid > 0) continue;  // increasing: moving away from the plate
        const double hp = s == 0 ? ha : h(p);
        if (hp <= 0) return p;  // at or below the plate and approaching
        const double hq = s + 2 == n ? hb : h(qq);
        if (hq < 0) return bracketed_root(h_dh, p, qq, hp, s == 0 ? da : h_dh(p).second);
      }
    }
    a = std::max(a, b);
    if (split) {
      if (which == 0) {
        which = 1;
        convex = true;
      } else {
        which = 0;
        k += 1;
        convex = false;
      }
    }
  }
  return t_end;
}

}  // namespace md
