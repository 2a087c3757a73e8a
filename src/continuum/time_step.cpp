#include "continuum/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"

namespace continuum {

const char* limit_name(Limit l) {
  switch (l) {
    case Limit::advective:
      return "advective";
    case Limit::viscous:
      return "viscous";
    case Limit::conductive:
      return "conductive";
    case Limit::cooling:
      return "cooling";
    case Limit::max_step:
      return "max_step";
    case Limit::sample:
      return "sample";
    case Limit::cycle_end:
      return "cycle_end";
    case Limit::retry:
      return "retry";
    case Limit::count:
      break;
  }
  return "?";
}

namespace {

// The per-cell rates are computed in vectorised chunks (the closures dominate: divisions and square
// roots), the maxima then taken in cell order by the same scalar code as before, so the result is the
// same to the bit (max is exact; NaN handling and the non-finite check unchanged). The interleaved
// state is transposed per chunk by single-stride loops (GCC 12 does not vectorise groups of 5).
constexpr std::ptrdiff_t chunk = 256;

struct RateArgs {
  const double* u;
  std::ptrdiff_t count;
  const ModelParams* m;
  const Closures* cl;
  double inv[3], inv2;
};

// Contact: the contact pressure's sound speed in the advective limit (an instance of its own, so that the
// default path does not evaluate it).
template <bool Law, bool Contact>
[[gnu::always_inline]] inline Rates rates_body(const RateArgs& a) {
  // Local copies: their members are then loop invariants the vectoriser can keep in registers (loads
  // through the pointers might alias the chunk arrays).
  const ModelParams m = *a.m;
  const Closures cl = *a.cl;
  const double inv0 = a.inv[0], inv1 = a.inv[1], inv2d = a.inv[2], inv2 = a.inv2;
  alignas(64) double V[ndof][chunk];
  alignas(64) double adv[chunk], visc[chunk], cond[chunk], cool[chunk];
  Rates r;
  for (std::ptrdiff_t c0 = 0; c0 < a.count; c0 += chunk) {
    const std::ptrdiff_t len = std::min(chunk, a.count - c0);
    const double* __restrict u = a.u + ndof * c0;
    for (int v = 0; v < ndof; ++v) {
      double* __restrict dst = V[v];
      for (std::ptrdiff_t t = 0; t < len; ++t) dst[t] = u[ndof * t + v];
    }
    double* __restrict pa = adv;
    double* __restrict pv = visc;
    double* __restrict pc = cond;
    double* __restrict pg = cool;
    const double* __restrict v0 = V[0], * __restrict v1 = V[1], * __restrict v2 = V[2], * __restrict v3 = V[3], * __restrict v4 = V[4];
#pragma GCC ivdep
    for (std::ptrdiff_t t = 0; t < len; ++t) {
      const double U[ndof] = {v0[t], v1[t], v2[t], v3[t], v4[t]};
      const Primitive w = to_primitive(U, m);
      Coefficients k = cl.evaluate_with_sound_speed_as<Law>(w.n, w.T);
      cap_diffusivities(k, w.n, m);
      const double cs = std::sqrt(Contact ? k.c2 + cl.contact_c2(w.n) : k.c2);
      pa[t] = (std::fabs(w.ux) + cs) * inv0 + (std::fabs(w.uy) + cs) * inv1 + (std::fabs(w.uz) + cs) * inv2d;
      const double in = 1.0 / w.n;
      pv[t] = 2.0 * ((4.0 / 3.0) * k.mu + k.lambda) * in * inv2;
      pc[t] = 2.0 * k.kappa * in * (2.0 / 3.0) * inv2;
      pg[t] = k.gamma * in * (2.0 / 3.0) / w.T;
    }
    for (std::ptrdiff_t t = 0; t < len; ++t) {
      r.advective = std::max(r.advective, adv[t]);
      r.viscous = std::max(r.viscous, visc[t]);
      r.conductive = std::max(r.conductive, cond[t]);
      if (m.cooling) r.cooling = std::max(r.cooling, cool[t]);
      r.nu_max = std::max(r.nu_max, Closures::solid_fraction(V[0][t]));
      // A non-finite state (NaN, inf) must stop the run: std::max ignores NaN, so make the rate infinite.
      if (!std::isfinite(adv[t]) || !std::isfinite(V[0][t]) || !std::isfinite(V[4][t]))
        r.advective = std::numeric_limits<double>::infinity();
    }
  }
  return r;
}

template <bool Law, bool Contact>
Rates rates_portable(const RateArgs& a) {
  return rates_body<Law, Contact>(a);
}
template <bool Law, bool Contact>
__attribute__((target("avx2"))) Rates rates_avx2(const RateArgs& a) {
  return rates_body<Law, Contact>(a);
}
template <bool Law, bool Contact>
__attribute__((target("avx512f"))) Rates rates_avx512(const RateArgs& a) {
  return rates_body<Law, Contact>(a);
}

using RatesFn = Rates (*)(const RateArgs&);
// The widest clone the processor runs (all give the same bits).
template <bool Law, bool Contact>
RatesFn widest_rates() {
  return __builtin_cpu_supports("avx512f") ? &rates_avx512<Law, Contact>
         : __builtin_cpu_supports("avx2")  ? &rates_avx2<Law, Contact>
                                           : &rates_portable<Law, Contact>;
}

}  // namespace

Rates local_rates(const Box& b, const double* u, const ModelParams& m, const Closures& cl) {
  RateArgs a{u, std::ptrdiff_t(b.owned_cells()), &m, &cl, {0, 0, 0}, 0};
  for (int d = 0; d < 3; ++d) {
    a.inv[d] = b.active(d) ? 1.0 / m.spacing[d] : 0.0;
    a.inv2 += a.inv[d] * a.inv[d];
  }
  // With the temperature-dependent restitution law or the constant one, with the contact pressure or without.
  static const RatesFn fn[2][2] = {{widest_rates<false, false>(), widest_rates<false, true>()},
                                   {widest_rates<true, false>(), widest_rates<true, true>()}};
  return fn[cl.thermal()][cl.contact()](a);
}

double TimeStepPolicy::physical_dt(const Rates& r, Limit* which) const {
  double dt = m_dt_max;
  Limit l = Limit::max_step;
  auto consider = [&](double rate, double factor, Limit what) {
    if (rate > 0 && factor / rate < dt) {
      dt = factor / rate;
      l = what;
    }
  };
  consider(r.advective, m_cfl, Limit::advective);
  consider(r.viscous, m_cfl, Limit::viscous);
  consider(r.conductive, m_cfl, Limit::conductive);
  consider(r.cooling, m_fcool, Limit::cooling);
  if (which) *which = l;
  return dt;
}

StepChoice TimeStepPolicy::choose(const Rates& r, double t, double t_event, Limit event) {
  StepChoice s;
  s.dt = physical_dt(r, &s.limit);
  if (!(s.dt >= m_dt_floor)) {  // also catches NaN rates
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "time step collapsed at t = %.9g: %s limit gives dt = %.3g below the floor -cont_dt_floor = %.3g "
                  "(rates: advective %.3g, viscous %.3g, conductive %.3g, cooling %.3g; max solid fraction %.4f)",
                  t, limit_name(s.limit), s.dt, m_dt_floor, r.advective, r.viscous, r.conductive, r.cooling, r.nu_max);
    throw core::Error(buf);
  }
  const double left = t_event - t;
  if (left <= s.dt) {
    s.dt = left;
    s.limit = event;
  } else if (left < 1.5 * s.dt) {
    s.dt = 0.5 * left;  // two equal steps instead of a full one and a sliver
    s.limit = event;
  }
  ++m_counts[int(s.limit)];
  return s;
}

std::string TimeStepPolicy::summary() const {
  std::uint64_t total = 0;
  for (auto c : m_counts) total += c;
  std::string out;
  for (int i = 0; i < int(Limit::count); ++i) {
    if (m_counts[i] == 0) continue;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s %.1f%%", out.empty() ? "" : ", ", limit_name(Limit(i)),
                  100.0 * double(m_counts[i]) / double(total));
    out += buf;
  }
  return out.empty() ? "no steps" : out;
}

}  // namespace continuum
