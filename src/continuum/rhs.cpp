#include "continuum/rhs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "continuum/kernels/flux.hpp"

// The loops below must compute every value with exactly the operations of the reference kernel
// (rhs_reference.cpp), in the same order: the tests compare the two bit for bit. Vectorisation keeps
// the bits (the same IEEE operations per lane; no reassociation without -ffast-math, no contraction
// with -ffp-contract=off). Loop bodies are always_inline templates; each is instantiated in three
// clones that differ only in the target ISA, picked at run time.

namespace continuum {

namespace {

#define CONT_INLINE [[gnu::always_inline]] inline

// Face coefficient: the arithmetic mean, but at most twice the smaller of the two (as the reference).
CONT_INLINE double bounded_mean(double a, double b) {
  return std::min(0.5 * (a + b), 2.0 * std::min(a, b));
}

// limited_slope() of flux.hpp with the limiter fixed at compile time and the sign test as a select.
// The MC minimum is over three non-negative values, so its order does not change the result.
template <Limiter Lim>
CONT_INLINE double slope(double a, double b) {
  if constexpr (Lim == Limiter::none) {
    return 0.5 * (a + b);
  } else {
    double r;
    if constexpr (Lim == Limiter::minmod) {
      r = std::fabs(a) < std::fabs(b) ? a : b;
    } else if constexpr (Lim == Limiter::mc) {
      const double s = a > 0 ? 1.0 : -1.0;
      r = s * std::min(std::min(2.0 * std::fabs(a), 2.0 * std::fabs(b)), 0.5 * std::fabs(a + b));
    } else {
      r = 2.0 * a * b / (a + b);
    }
    return a * b <= 0 ? 0.0 : r;
  }
}

// MUSCL face values left and right of the face between cells L and R (as the reference's recon).
template <Limiter Lim>
CONT_INLINE double left(const double* w, std::ptrdiff_t LL, std::ptrdiff_t L, std::ptrdiff_t R) {
  return w[L] + 0.5 * slope<Lim>(w[L] - w[LL], w[R] - w[L]);
}
template <Limiter Lim>
CONT_INLINE double right(const double* w, std::ptrdiff_t L, std::ptrdiff_t R, std::ptrdiff_t RR) {
  return w[R] - 0.5 * slope<Lim>(w[R] - w[L], w[RR] - w[R]);
}

enum class Inviscid { central, central_dissipation, central_shock, rusanov, muscl };

// The per-cell work arrays (a window of z planes in the ghosted layout), read only by the face loops.
struct Work {
  const double *n, *ux, *uy, *uz, *T, *p, *E, *mu, *lam, *kap, *gam, *c;
};

struct FaceArgs {
  Work w;
  double* F[ndof];                 // this direction's flux arrays (slab-relative index)
  std::ptrdiff_t sD = 0;           // stride of the face's direction (ghosted layout)
  std::ptrdiff_t s1 = 0, s2 = 0;   // strides of the tangential directions, 0 where inactive
  double idD = 0, q1 = 0, q2 = 0;  // 1/dx_D and 1/(4 dx_E) of the tangential ones
  double eps4 = 0;                 // lateral fourth-difference coefficient (central_dissipation, _shock)
  double k2 = 0;                   // lateral second-difference coefficient (central_shock)
  const Closures* cl = nullptr;
  // Inelastic wall plane only: the gas cell is R + in_off; the loss leaves the gas.
  std::ptrdiff_t in_off = 0;
  bool plate = false;
  double e_wall = 0;
  // -cont_hydrostatic_reconstruction (z faces): g_eff dz, and at a wall plane which side is the ghost
  // (-1: the plate, the face's lower side; +1: the ceiling, the upper side; 0: no wall).
  double gdz = 0;
  int mirror = 0;
};

// Face fluxes of direction D for the faces whose upper cell has index R0 + t, t < len, in the work
// window (the ghosted layout, offset to the window's first plane), written at slab-relative index f0 + t.
template <int D, Inviscid I, Limiter Lim, bool Wall, bool WB, bool Law>
CONT_INLINE void face_run(const FaceArgs& a, std::ptrdiff_t R0, std::ptrdiff_t f0, std::ptrdiff_t len) {
  constexpr int E1 = (D + 1) % 3, E2 = (D + 2) % 3;
  const double* __restrict n = a.w.n;
  const double* __restrict ux = a.w.ux;
  const double* __restrict uy = a.w.uy;
  const double* __restrict uz = a.w.uz;
  const double* __restrict T = a.w.T;
  const double* __restrict p = a.w.p;
  const double* __restrict E = a.w.E;
  const double* __restrict mu_c = a.w.mu;
  const double* __restrict lam_c = a.w.lam;
  const double* __restrict kap_c = a.w.kap;
  const double* __restrict cs = a.w.c;
  double* __restrict F0 = a.F[0] + f0;
  double* __restrict F1 = a.F[1] + f0;
  double* __restrict F2 = a.F[2] + f0;
  double* __restrict F3 = a.F[3] + f0;
  double* __restrict F4 = a.F[4] + f0;
  const std::ptrdiff_t sD = a.sD, s1 = a.s1, s2 = a.s2;
  const double idD = a.idD, q1 = a.q1, q2 = a.q2, eps4 = a.eps4, k2 = a.k2;
  const Closures cl = *a.cl;
  const std::ptrdiff_t in_off = a.in_off;
  const bool plate = a.plate;
  const double e_wall = a.e_wall;
  const double gdz = a.gdz;
  const int mirror = a.mirror;

#pragma GCC ivdep
  for (std::ptrdiff_t t = 0; t < len; ++t) {
    const std::ptrdiff_t R = R0 + t, L = R - sD;
    const double uf[3] = {0.5 * (ux[L] + ux[R]), 0.5 * (uy[L] + uy[R]), 0.5 * (uz[L] + uz[R])};
    const double mu = bounded_mean(mu_c[L], mu_c[R]);
    const double lam = bounded_mean(lam_c[L], lam_c[R]);
    const double kap = bounded_mean(kap_c[L], kap_c[R]);

    // Velocity gradient at the face, g[e][a] = d u_a / d x_e (an inactive tangential direction has
    // stride 0, so its difference is exactly +0, the reference's constant).
    double g[3][3];
    const double* U[3] = {ux, uy, uz};
    for (int c = 0; c < 3; ++c) {
      const double* ua = U[c];
      g[D][c] = (ua[R] - ua[L]) * idD;
      g[E1][c] = q1 * ((ua[L + s1] - ua[L - s1]) + (ua[R + s1] - ua[R - s1]));
      g[E2][c] = q2 * ((ua[L + s2] - ua[L - s2]) + (ua[R + s2] - ua[R - s2]));
    }
    const double div = g[0][0] + g[1][1] + g[2][2];
    double tau[3];
    for (int c = 0; c < 3; ++c) tau[c] = mu * (g[D][c] + g[c][D]);
    tau[D] += (lam - (2.0 / 3.0) * mu) * div;

    double Ff[ndof];
    if constexpr (I == Inviscid::central || I == Inviscid::central_dissipation || I == Inviscid::central_shock) {
      const double nf = 0.5 * (n[L] + n[R]);
      const double pf = 0.5 * (p[L] + p[R]);
      const double Ef = 0.5 * (E[L] + E[R]);
      const double mflux = nf * uf[D];
      Ff[0] = mflux;
      Ff[1] = mflux * uf[0];
      Ff[2] = mflux * uf[1];
      Ff[3] = mflux * uf[2];
      Ff[1 + D] += pf;
      Ff[4] = (Ef + pf) * uf[D];
      if constexpr (I == Inviscid::central_dissipation) {
        const std::ptrdiff_t LL = L - sD, RR = R + sD;
        const double s = std::max(std::fabs(uf[D]) + cs[L], std::fabs(uf[D]) + cs[R]);
        const double d = eps4 * s;
        Ff[0] += d * (n[RR] - 3.0 * n[R] + 3.0 * n[L] - n[LL]);
        Ff[1] += d * (n[RR] * ux[RR] - 3.0 * n[R] * ux[R] + 3.0 * n[L] * ux[L] - n[LL] * ux[LL]);
        Ff[2] += d * (n[RR] * uy[RR] - 3.0 * n[R] * uy[R] + 3.0 * n[L] * uy[L] - n[LL] * uy[LL]);
        Ff[3] += d * (n[RR] * uz[RR] - 3.0 * n[R] * uz[R] + 3.0 * n[L] * uz[L] - n[LL] * uz[LL]);
        Ff[4] += d * (E[RR] - 3.0 * E[R] + 3.0 * E[L] - E[LL]);
      }
      if constexpr (I == Inviscid::central_shock) {
        // The reference's JST pair (rhs_reference.cpp), the same operations in the same order.
        const std::ptrdiff_t LL = L - sD, RR = R + sD;
        const double s = std::max(std::fabs(uf[D]) + cs[L], std::fabs(uf[D]) + cs[R]);
        const double sl = std::fabs(n[R] - 2.0 * n[L] + n[LL]) / (n[R] + 2.0 * n[L] + n[LL]);
        const double sr = std::fabs(n[RR] - 2.0 * n[R] + n[L]) / (n[RR] + 2.0 * n[R] + n[L]);
        const double e2 = k2 * std::max(sl, sr);
        const double d = std::max(0.0, eps4 - e2) * s;
        const double b = e2 * s;
        Ff[0] += d * (n[RR] - 3.0 * n[R] + 3.0 * n[L] - n[LL]) - b * (n[R] - n[L]);
        Ff[1] += d * (n[RR] * ux[RR] - 3.0 * n[R] * ux[R] + 3.0 * n[L] * ux[L] - n[LL] * ux[LL]) -
                 b * (n[R] * ux[R] - n[L] * ux[L]);
        Ff[2] += d * (n[RR] * uy[RR] - 3.0 * n[R] * uy[R] + 3.0 * n[L] * uy[L] - n[LL] * uy[LL]) -
                 b * (n[R] * uy[R] - n[L] * uy[L]);
        Ff[3] += d * (n[RR] * uz[RR] - 3.0 * n[R] * uz[R] + 3.0 * n[L] * uz[L] - n[LL] * uz[LL]) -
                 b * (n[R] * uz[R] - n[L] * uz[L]);
        Ff[4] += d * (E[RR] - 3.0 * E[R] + 3.0 * E[L] - E[LL]) - b * (E[R] - E[L]);
      }
    } else if constexpr (I == Inviscid::rusanov) {
      const FaceState sl{n[L], {ux[L], uy[L], uz[L]}, T[L], p[L], E[L], cs[L]};
      const FaceState sr{n[R], {ux[R], uy[R], uz[R]}, T[R], p[R], E[R], cs[R]};
      rusanov_flux(sl, sr, D, Ff);
    } else {
      const std::ptrdiff_t LL = L - sD, RR = R + sD;
      const double nl = left<Lim>(n, LL, L, R), nr = right<Lim>(n, L, R, RR);
      const double xl = left<Lim>(ux, LL, L, R), xr = right<Lim>(ux, L, R, RR);
      const double yl = left<Lim>(uy, LL, L, R), yr = right<Lim>(uy, L, R, RR);
      const double zl = left<Lim>(uz, LL, L, R), zr = right<Lim>(uz, L, R, RR);
      const double tl = left<Lim>(T, LL, L, R), tr = right<Lim>(T, L, R, RR);
      // Wave speeds from the cells (local Lax-Friedrichs), pressures from the reconstructed states.
      FaceState sl = face_state<Law>(nl, xl, yl, zl, tl, cl, cs[L]);
      FaceState sr = face_state<Law>(nr, xr, yr, zr, tr, cl, cs[R]);
      if constexpr (WB) {  // the reference's well-balanced z faces, the same operations in the same order
        auto sl_fn = [](double x, double y) { return slope<Lim>(x, y); };
        const double pl = hydrostatic_face_pressure<1>(p[L], n[L], p[R], n[R], p[LL], n[LL], gdz, sl_fn);
        const double pr = hydrostatic_face_pressure<-1>(p[R], n[R], p[L], n[L], p[RR], n[RR], gdz, sl_fn);
        sl = hydrostatic_state(sl, pl, p[L], n[L], gdz, cl);
        sr = hydrostatic_state(sr, pr, p[R], n[R], gdz, cl);
        mirror_density(sl, sr, mirror < 0);
        mirror_density(sr, sl, mirror > 0);
      }
      rusanov_flux(sl, sr, D, Ff);
    }
    // Viscous stress and its work.
    Ff[1] -= tau[0];
    Ff[2] -= tau[1];
    Ff[3] -= tau[2];
    Ff[4] -= tau[0] * uf[0] + tau[1] * uf[1] + tau[2] * uf[2];
    if constexpr (Wall) {  // the inelastic wall's loss instead of the heat flux
      const std::ptrdiff_t in = R + in_off;
      const double loss = cl.wall_dissipation(n[in], T[in], e_wall);
      Ff[4] += plate ? -loss : loss;
    } else {
      Ff[4] -= kap * (T[R] - T[L]) * idD;
    }
    F0[t] = Ff[0];
    F1[t] = Ff[1];
    F2[t] = Ff[2];
    F3[t] = Ff[3];
    F4[t] = Ff[4];
  }
}

// Primitives and coefficients of cells [0, count) of the ghosted block. The conserved values are
// interleaved (ndof per cell, PETSc's layout), which GCC 12 does not vectorise (groups of 5): each
// chunk is first transposed by single-stride loops into L1-resident arrays.
constexpr std::ptrdiff_t chunk = 256;
// Owned cells per z slab (sets the slab height P; the work window is P + 4 planes).
constexpr int kSlabCells = 1024;

struct PrimArgs {
  const double* u;
  double *n, *ux, *uy, *uz, *T, *p, *E, *mu, *lam, *kap, *gam, *c;
  double *rho, *mz;  // the raw n and n u_z (the gravity source uses them, not the floored values)
  const ModelParams* model;
  const Closures* cl;
};

template <bool NeedC, bool Law>
CONT_INLINE void prim_run(const PrimArgs& a, std::ptrdiff_t begin, std::ptrdiff_t count) {
  // Local copies: their members are then loop invariants the vectoriser can keep in registers.
  const ModelParams m = *a.model;
  const Closures cl = *a.cl;
  alignas(64) double V[ndof][chunk];
  for (std::ptrdiff_t c0 = begin; c0 < begin + count; c0 += chunk) {
    const std::ptrdiff_t len = std::min(chunk, begin + count - c0);
    const double* __restrict u = a.u + ndof * c0;
    for (int v = 0; v < ndof; ++v) {
      double* __restrict dst = V[v];
      for (std::ptrdiff_t t = 0; t < len; ++t) dst[t] = u[ndof * t + v];
    }
    double* __restrict n = a.n + c0;
    double* __restrict ux = a.ux + c0;
    double* __restrict uy = a.uy + c0;
    double* __restrict uz = a.uz + c0;
    double* __restrict T = a.T + c0;
    double* __restrict p = a.p + c0;
    double* __restrict E = a.E + c0;
    double* __restrict mu = a.mu + c0;
    double* __restrict lam = a.lam + c0;
    double* __restrict kap = a.kap + c0;
    double* __restrict gam = a.gam + c0;
    double* __restrict cs = NeedC ? a.c + c0 : nullptr;
    double* __restrict rho = a.rho + c0;
    double* __restrict mz = a.mz + c0;
#pragma GCC ivdep
    for (std::ptrdiff_t t = 0; t < len; ++t) {
      const double U[ndof] = {V[0][t], V[1][t], V[2][t], V[3][t], V[4][t]};
      const Primitive w = to_primitive(U, m);
      Coefficients k = NeedC ? cl.evaluate_with_sound_speed_as<Law>(w.n, w.T) : cl.evaluate_as<Law>(w.n, w.T);
      cap_diffusivities(k, w.n, m);
      n[t] = w.n;
      ux[t] = w.ux;
      uy[t] = w.uy;
      uz[t] = w.uz;
      T[t] = w.T;
      p[t] = k.p;
      E[t] = U[4];
      mu[t] = k.mu;
      lam[t] = k.lambda;
      kap[t] = k.kappa;
      gam[t] = k.gamma;
      if constexpr (NeedC) cs[t] = std::sqrt(k.c2);
      rho[t] = U[0];
      mz[t] = U[3];
    }
  }
}

// -div F + S for the cells with window indices g0 + t, t < len (a slab's flat range: lanes in ghost
// columns are computed and never used), written at slab-relative index f0 + t of the R arrays; the
// owned rows are then interleaved into the output by interleave_run.
struct SumArgs {
  const double* F[3][ndof];
  double* R[ndof];       // slab results, slab-relative index
  std::ptrdiff_t sf[3];  // plus-face offset per direction (the ghosted strides)
  double id[3];
  const double* rho;  // raw n and n u_z (work window)
  const double* mz;
  const double* gam;
  double g_eff;
};

template <bool AX, bool AY, bool Cool, bool FaceWork>
CONT_INLINE void sum_run(const SumArgs& a, std::ptrdiff_t g0, std::ptrdiff_t f0, std::ptrdiff_t len) {
  const double g_eff = a.g_eff;
  const std::ptrdiff_t sx = a.sf[0], sy = a.sf[1], sz = a.sf[2];
  const double idx = a.id[0], idy = a.id[1], idz = a.id[2];
  // An inactive direction has no flux arrays (its pointers stay null and unused).
  auto at = [&](int d, int c) { return a.F[d][c] ? a.F[d][c] + f0 : nullptr; };
  const double* __restrict X0 = at(0, 0), * __restrict X1 = at(0, 1), * __restrict X2 = at(0, 2), * __restrict X3 = at(0, 3), * __restrict X4 = at(0, 4);
  const double* __restrict Y0 = at(1, 0), * __restrict Y1 = at(1, 1), * __restrict Y2 = at(1, 2), * __restrict Y3 = at(1, 3), * __restrict Y4 = at(1, 4);
  const double* __restrict Z0 = at(2, 0), * __restrict Z1 = at(2, 1), * __restrict Z2 = at(2, 2), * __restrict Z3 = at(2, 3), * __restrict Z4 = at(2, 4);
  const double* __restrict rho = a.rho + g0;
  const double* __restrict mz = a.mz + g0;
  const double* __restrict gam = a.gam + g0;
  double* __restrict R0 = a.R[0] + f0;
  double* __restrict R1 = a.R[1] + f0;
  double* __restrict R2 = a.R[2] + f0;
  double* __restrict R3 = a.R[3] + f0;
  double* __restrict R4 = a.R[4] + f0;
#pragma GCC ivdep
  for (std::ptrdiff_t t = 0; t < len; ++t) {
    double r0 = 0, r1 = 0, r2 = 0, r3 = 0, r4 = 0;
    if constexpr (AX) {
      r0 -= (X0[t + sx] - X0[t]) * idx;
      r1 -= (X1[t + sx] - X1[t]) * idx;
      r2 -= (X2[t + sx] - X2[t]) * idx;
      r3 -= (X3[t + sx] - X3[t]) * idx;
      r4 -= (X4[t + sx] - X4[t]) * idx;
    }
    if constexpr (AY) {
      r0 -= (Y0[t + sy] - Y0[t]) * idy;
      r1 -= (Y1[t + sy] - Y1[t]) * idy;
      r2 -= (Y2[t + sy] - Y2[t]) * idy;
      r3 -= (Y3[t + sy] - Y3[t]) * idy;
      r4 -= (Y4[t + sy] - Y4[t]) * idy;
    }
    r0 -= (Z0[t + sz] - Z0[t]) * idz;
    r1 -= (Z1[t + sz] - Z1[t]) * idz;
    r2 -= (Z2[t + sz] - Z2[t]) * idz;
    r3 -= (Z3[t + sz] - Z3[t]) * idz;
    r4 -= (Z4[t + sz] - Z4[t]) * idz;
    r3 -= rho[t] * g_eff;
    if constexpr (FaceWork) {
      r4 -= 0.5 * (Z0[t] + Z0[t + sz]) * g_eff;
    } else {
      r4 -= mz[t] * g_eff;
    }
    if constexpr (Cool) r4 -= gam[t];
    R0[t] = r0;
    R1[t] = r1;
    R2[t] = r2;
    R3[t] = r3;
    R4[t] = r4;
  }
}

// One owned row of slab results (slab-relative f0 + t) into the interleaved output (owned o0 + t).
CONT_INLINE void interleave_run(double* const R[ndof], std::ptrdiff_t f0, double* rhs, std::ptrdiff_t o0,
                                std::ptrdiff_t len) {
  double* __restrict out = rhs + ndof * o0;
  for (int v = 0; v < ndof; ++v) {
    const double* __restrict src = R[v] + f0;
    for (std::ptrdiff_t t = 0; t < len; ++t) out[ndof * t + v] = src[t];
  }
}

using FaceFn = void (*)(const FaceArgs&, std::ptrdiff_t, std::ptrdiff_t, std::ptrdiff_t);
using PrimFn = void (*)(const PrimArgs&, std::ptrdiff_t, std::ptrdiff_t);
using SumFn = void (*)(const SumArgs&, std::ptrdiff_t, std::ptrdiff_t, std::ptrdiff_t);

// The three clones of every loop: baseline ISA, AVX2, AVX-512.
#define CONT_CLONES(SUFFIX, TARGET)                                                                         \
  template <int D, Inviscid I, Limiter Lim, bool Wall, bool WB, bool Law>                                   \
  TARGET void faces_##SUFFIX(const FaceArgs& a, std::ptrdiff_t R0, std::ptrdiff_t f0, std::ptrdiff_t len) { \
    face_run<D, I, Lim, Wall, WB, Law>(a, R0, f0, len);                                                     \
  }                                                                                                         \
  template <bool NeedC, bool Law>                                                                           \
  TARGET void prims_##SUFFIX(const PrimArgs& a, std::ptrdiff_t begin, std::ptrdiff_t count) {               \
    prim_run<NeedC, Law>(a, begin, count);                                                                  \
  }                                                                                                         \
  template <bool AX, bool AY, bool Cool, bool FaceWork>                                                     \
  TARGET void sums_##SUFFIX(const SumArgs& a, std::ptrdiff_t g0, std::ptrdiff_t f0, std::ptrdiff_t len) {   \
    sum_run<AX, AY, Cool, FaceWork>(a, g0, f0, len);                                                        \
  }

CONT_CLONES(portable, )
CONT_CLONES(avx2, __attribute__((target("avx2"))))
CONT_CLONES(avx512, __attribute__((target("avx512f"))))

template <int D, Inviscid I, Limiter Lim, bool Wall, bool WB = false, bool Law = false>
FaceFn pick_face(RhsVariant v) {
  switch (v) {
    case RhsVariant::avx2:
      return &faces_avx2<D, I, Lim, Wall, WB, Law>;
    case RhsVariant::avx512:
      return &faces_avx512<D, I, Lim, Wall, WB, Law>;
    default:
      return &faces_portable<D, I, Lim, Wall, WB, Law>;
  }
}

// The well-balanced MUSCL z faces (-cont_hydrostatic_reconstruction), one instance per limiter.
template <bool Wall>
FaceFn pick_hydrostatic_face(RhsVariant v, Limiter lim) {
  switch (lim) {
    case Limiter::minmod:
      return pick_face<2, Inviscid::muscl, Limiter::minmod, Wall, true>(v);
    case Limiter::van_leer:
      return pick_face<2, Inviscid::muscl, Limiter::van_leer, Wall, true>(v);
    case Limiter::none:
      return pick_face<2, Inviscid::muscl, Limiter::none, Wall, true>(v);
    case Limiter::mc:
      break;
  }
  return pick_face<2, Inviscid::muscl, Limiter::mc, Wall, true>(v);
}

// The temperature-dependent restitution law (-cont_restitution_law bizon_thermal) changes only the
// MUSCL faces (their pressures are the reconstructed states'; the central and Rusanov faces take the
// cells' p, computed with the law by the primitives): one instance per limiter.
template <int D, bool Wall>
FaceFn pick_law_face(RhsVariant v, Limiter lim) {
  switch (lim) {
    case Limiter::minmod:
      return pick_face<D, Inviscid::muscl, Limiter::minmod, Wall, false, true>(v);
    case Limiter::van_leer:
      return pick_face<D, Inviscid::muscl, Limiter::van_leer, Wall, false, true>(v);
    case Limiter::none:
      return pick_face<D, Inviscid::muscl, Limiter::none, Wall, false, true>(v);
    case Limiter::mc:
      break;
  }
  return pick_face<D, Inviscid::muscl, Limiter::mc, Wall, false, true>(v);
}

template <int D, bool Wall>
FaceFn pick_face(RhsVariant v, Inviscid I, Limiter lim, bool law) {
  if (law && I == Inviscid::muscl) return pick_law_face<D, Wall>(v, lim);
  switch (I) {
    case Inviscid::central:
      return pick_face<D, Inviscid::central, Limiter::mc, Wall>(v);
    case Inviscid::central_dissipation:
      return pick_face<D, Inviscid::central_dissipation, Limiter::mc, Wall>(v);
    case Inviscid::central_shock:
      return pick_face<D, Inviscid::central_shock, Limiter::mc, Wall>(v);
    case Inviscid::rusanov:
      return pick_face<D, Inviscid::rusanov, Limiter::mc, Wall>(v);
    case Inviscid::muscl:
      break;
  }
  switch (lim) {
    case Limiter::minmod:
      return pick_face<D, Inviscid::muscl, Limiter::minmod, Wall>(v);
    case Limiter::van_leer:
      return pick_face<D, Inviscid::muscl, Limiter::van_leer, Wall>(v);
    case Limiter::none:
      return pick_face<D, Inviscid::muscl, Limiter::none, Wall>(v);
    case Limiter::mc:
      break;
  }
  return pick_face<D, Inviscid::muscl, Limiter::mc, Wall>(v);
}

FaceFn pick_face(RhsVariant v, int D, bool wall, Inviscid I, Limiter lim, bool hydrostatic, bool law) {
  if (D == 2 && hydrostatic && I == Inviscid::muscl)  // (not with the law: options.cpp refuses it)
    return wall ? pick_hydrostatic_face<true>(v, lim) : pick_hydrostatic_face<false>(v, lim);
  if (D == 0) return pick_face<0, false>(v, I, lim, law);
  if (D == 1) return pick_face<1, false>(v, I, lim, law);
  return wall ? pick_face<2, true>(v, I, lim, law) : pick_face<2, false>(v, I, lim, law);
}

template <bool Law>
PrimFn pick_prim(RhsVariant v, bool need_c) {
  switch (v) {
    case RhsVariant::avx2:
      return need_c ? &prims_avx2<true, Law> : &prims_avx2<false, Law>;
    case RhsVariant::avx512:
      return need_c ? &prims_avx512<true, Law> : &prims_avx512<false, Law>;
    default:
      return need_c ? &prims_portable<true, Law> : &prims_portable<false, Law>;
  }
}

PrimFn pick_prim(RhsVariant v, bool need_c, bool law) {
  return law ? pick_prim<true>(v, need_c) : pick_prim<false>(v, need_c);
}

template <bool AX, bool AY, bool Cool, bool FaceWork>
SumFn pick_sum(RhsVariant v) {
  switch (v) {
    case RhsVariant::avx2:
      return &sums_avx2<AX, AY, Cool, FaceWork>;
    case RhsVariant::avx512:
      return &sums_avx512<AX, AY, Cool, FaceWork>;
    default:
      return &sums_portable<AX, AY, Cool, FaceWork>;
  }
}

template <bool AX, bool AY>
SumFn pick_sum(RhsVariant v, bool cool, bool face_work) {
  if (cool) return face_work ? pick_sum<AX, AY, true, true>(v) : pick_sum<AX, AY, true, false>(v);
  return face_work ? pick_sum<AX, AY, false, true>(v) : pick_sum<AX, AY, false, false>(v);
}

SumFn pick_sum(RhsVariant v, bool ax, bool ay, bool cool, bool face_work) {
  if (ax && ay) return pick_sum<true, true>(v, cool, face_work);
  if (ax) return pick_sum<true, false>(v, cool, face_work);
  if (ay) return pick_sum<false, true>(v, cool, face_work);
  return pick_sum<false, false>(v, cool, face_work);
}

}  // namespace

const char* rhs_variant_name(RhsVariant v) {
  switch (v) {
    case RhsVariant::reference:
      return "reference";
    case RhsVariant::portable:
      return "portable";
    case RhsVariant::avx2:
      return "avx2";
    case RhsVariant::avx512:
      return "avx512";
    case RhsVariant::best:
      return "best";
  }
  return "?";
}

bool rhs_variant_supported(RhsVariant v) {
  switch (v) {
    case RhsVariant::avx2:
      return __builtin_cpu_supports("avx2");
    case RhsVariant::avx512:
      return __builtin_cpu_supports("avx512f");
    default:
      return true;
  }
}

RhsKernel::RhsKernel(const ModelParams& model, RhsVariant variant)
    : m_model(model), m_closures(model.closures), m_reference(model) {
  set_variant(variant);
}

void RhsKernel::set_variant(RhsVariant v) {
  if (v == RhsVariant::best)
    v = rhs_variant_supported(RhsVariant::avx512) ? RhsVariant::avx512
        : rhs_variant_supported(RhsVariant::avx2) ? RhsVariant::avx2
                                                  : RhsVariant::portable;
  if (!rhs_variant_supported(v))
    throw std::invalid_argument(std::string("RHS kernel variant not supported by this processor: ") +
                                rhs_variant_name(v));
  m_variant = v;
}

// The work arrays hold a window of P + 4 z planes (a slab and the two planes on either side that its
// stencils read), filled plane by plane inside fluxes() just before the slab that first reads them, so
// that they stay in cache (the per-cell values do not depend on where they are computed). Each array is
// a mirrored ring: the window starts at cell offset (win_lo - gz0) * plane modulo the ring's capacity
// and is contiguous from there, so advancing it moves nothing (where the double mapping is not
// available, the kept planes are moved to the front instead).
void RhsKernel::primitives(const Box&, const double*) {}

void RhsKernel::fluxes(const Box& b, const double* u, double g_eff, double* rhs, bool lid) {
  const bool act[3] = {b.active(0), b.active(1), b.active(2)};
  const std::ptrdiff_t st[3] = {b.stride(0), b.stride(1), b.stride(2)};
  const std::ptrdiff_t plane = st[2];  // ghosted cells per z plane
  const int s0 = b.start[0], s1 = b.start[1], n0 = b.size[0], n1 = b.size[1];
  const int kbeg = b.start[2], kend = b.start[2] + b.size[2], nzg = b.global[2];
  auto gidx = [&](int i, int j, int k) { return std::ptrdiff_t(b.ghost_index(i, j, k)); };

  // Slab height: about kSlabCells owned cells per slab (a 21 x 21 plane: 2 planes; a column: 1024
  // cells), so the loops are long and the slab's fluxes and work window stay in cache (L2 of 512 KiB:
  // 2 planes were 10-15 % faster than 4 on such a core once the window was no longer copied).
  const int P = std::clamp(kSlabCells / std::max(1, n0 * n1), 1, b.size[2]);

  // The window of work planes: global planes [win_lo, win_hi] are computed, plane p at window cell
  // offset (p - win_lo) * plane.
  const bool need_c = m_model.flux != FluxScheme::central;
  const int nwork = need_c ? kSlots : kC;
  const std::size_t wcells = std::size_t(plane) * std::size_t(P + 4);
  // Array a's window also starts 4a cache lines further into its ring: the rings are page aligned, and
  // the same offset in all of them would put the 14 arrays' current lines into one L1 set (8 ways).
  auto stagger = [](int a) { return std::size_t(32 * a); };
  for (int a = 0; a < nwork; ++a) m_work[a].reserve(wcells + stagger(a));
  bool mirrored = true;
  for (int a = 0; a < nwork; ++a) mirrored = mirrored && m_work[a].mirrored();
  const PrimFn prim = pick_prim(m_variant, need_c, m_closures.thermal());
  const int gz0 = b.ghost_start[2], gz1 = b.ghost_start[2] + b.ghost_size[2] - 1;  // ghosted planes
  int win_lo = gz0, win_hi = gz0 - 1;
  double* win[kSlots] = {};  // each work array's window start
  auto plane_start = [&](int k) { return gidx(b.ghost_start[0], b.ghost_start[1], k); };
  // Moves the window to start at global plane lo and computes the planes up to hi.
  auto window = [&](int lo, int hi) {
    const int keep_lo = std::max(lo, win_lo);
    if (!mirrored && keep_lo <= win_hi && lo > win_lo)
      for (int a = 0; a < nwork; ++a)
        std::memmove(m_work[a].data(), m_work[a].data() + std::size_t(keep_lo - win_lo) * plane,
                     sizeof(double) * std::size_t(win_hi - keep_lo + 1) * plane);
    if (win_hi < lo) win_hi = lo - 1;
    win_lo = lo;
    for (int a = 0; a < nwork; ++a) {
      const std::size_t cap = m_work[a].capacity();
      win[a] = m_work[a].data() + (mirrored ? (std::size_t(win_lo - gz0) * std::size_t(plane) + stagger(a)) % cap : 0);
    }
    if (hi <= win_hi) return;
    const std::ptrdiff_t slot = std::ptrdiff_t(win_hi + 1 - lo) * plane;
    auto at = [&](int a) { return win[a] + slot; };
    const PrimArgs pa{u + ndof * plane_start(win_hi + 1),
                      at(kN),
                      at(kUx),
                      at(kUy),
                      at(kUz),
                      at(kT),
                      at(kP),
                      at(kE),
                      at(kMu),
                      at(kLam),
                      at(kKap),
                      at(kGam),
                      need_c ? at(kC) : nullptr,
                      at(kRho),
                      at(kMz),
                      &m_model,
                      &m_closures};
    prim(pa, 0, std::ptrdiff_t(hi - win_hi) * plane);
    if (need_c && m_closures.params().contact_upwind) {  // as the reference: c = sqrt(c^2 + d p_c / d n)
      const std::ptrdiff_t len = std::ptrdiff_t(hi - win_hi) * plane;
      double* __restrict cs = at(kC);
      const double* __restrict nn = at(kN);
      for (std::ptrdiff_t t = 0; t < len; ++t) cs[t] = std::sqrt(cs[t] * cs[t] + m_closures.contact_c2(nn[t]));
    }
    win_hi = hi;
  };
  for (int d = 0; d < 3; ++d)
    for (int c = 0; c < ndof; ++c)
      if (act[d]) m_flux[d][c].resize(std::size_t(plane) * (P + (d == 2 ? 1 : 0)));

  const bool muscl_z = m_model.flux == FluxScheme::muscl_z;
  FaceArgs fa[3];
  FaceFn face[3] = {nullptr, nullptr, nullptr}, wall_face = nullptr;
  for (int D = 0; D < 3; ++D) {
    if (!act[D]) continue;
    const int e1 = (D + 1) % 3, e2 = (D + 2) % 3;
    FaceArgs& a = fa[D];
    for (int c = 0; c < ndof; ++c) a.F[c] = m_flux[D][c].data();
    a.sD = st[D];
    a.s1 = act[e1] ? st[e1] : 0;
    a.s2 = act[e2] ? st[e2] : 0;
    a.idD = 1.0 / m_model.spacing[D];
    a.q1 = 0.25 / m_model.spacing[e1];
    a.q2 = 0.25 / m_model.spacing[e2];
    a.eps4 = muscl_z && D != 2 ? m_model.lateral_dissipation : 0.0;
    a.k2 = muscl_z && D != 2 ? m_model.lateral_shock : 0.0;
    a.cl = &m_closures;
    const FluxScheme scheme = muscl_z ? (D == 2 ? FluxScheme::muscl : FluxScheme::central) : m_model.flux;
    const Inviscid inv =
        scheme == FluxScheme::central
            ? (a.k2 > 0 ? Inviscid::central_shock : (a.eps4 > 0 ? Inviscid::central_dissipation : Inviscid::central))
            : (scheme == FluxScheme::rusanov ? Inviscid::rusanov : Inviscid::muscl);
    const bool hydrostatic = D == 2 && m_model.hydrostatic_reconstruction;
    face[D] = pick_face(m_variant, D, false, inv, m_model.limiter, hydrostatic, m_closures.thermal());
    if (D == 2) wall_face = pick_face(m_variant, 2, true, inv, m_model.limiter, hydrostatic, m_closures.thermal());
    if (D == 2) a.gdz = g_eff * m_model.spacing[2];
  }
  // The inelastic walls' planes use their own instance: the wall loss replaces the heat flux.
  const bool bottom_loss = m_model.walls && m_model.bottom.thermal == ThermalBC::inelastic;
  const bool top_loss = m_model.walls && !lid && m_model.top.thermal == ThermalBC::inelastic;
  // The well-balanced z faces treat the wall planes apart too (the ghost side takes the inside's density).
  const bool wb_walls = m_model.walls && m_model.hydrostatic_reconstruction;

  SumArgs sa{};
  for (int d = 0; d < 3; ++d) {
    for (int c = 0; c < ndof; ++c) sa.F[d][c] = act[d] ? m_flux[d][c].data() : nullptr;
    sa.sf[d] = st[d];
    sa.id[d] = 1.0 / m_model.spacing[d];
  }
  sa.g_eff = g_eff;
  for (int c = 0; c < ndof; ++c) {
    m_sum[c].resize(std::size_t(plane) * P);
    sa.R[c] = m_sum[c].data();
  }
  const SumFn sum =
      pick_sum(m_variant, act[0], act[1], m_model.cooling, m_model.gravity_work == ModelParams::GravityWork::face);
  const bool one_run = n0 * n1 == 1 && plane == 1;  // the column: a slab is one contiguous run

  for (int k0 = kbeg; k0 < kend; k0 += P) {
    const int k1 = std::min(k0 + P, kend);
    window(std::max(k0 - 2, gz0), std::min(k1 + 1, gz1));  // the slab's faces read planes k0 - 2 .. k1 + 1
    const Work w{win[kN], win[kUx], win[kUy],  win[kUz],  win[kT],   win[kP],
                 win[kE], win[kMu], win[kLam], win[kKap], win[kGam], need_c ? win[kC] : nullptr};
    for (auto& a : fa) a.w = w;
    sa.rho = win[kRho];
    sa.mz = win[kMz];
    sa.gam = win[kGam];
    const std::ptrdiff_t base = plane_start(k0);    // flux buffers: slab-relative index
    const std::ptrdiff_t wb = plane_start(win_lo);  // work arrays: window-relative index
    // z faces of planes kf0..k1 (the face below plane k has upper cell in plane k); the slab's bottom
    // faces are the previous slab's top faces, moved to the front of the buffer.
    int kf0 = k0;
    if (k0 > kbeg) {
      const std::size_t top = std::size_t(plane) * std::size_t(P);  // every slab but the last has P planes
      for (int c = 0; c < ndof; ++c)
        std::memcpy(m_flux[2][c].data(), m_flux[2][c].data() + top, sizeof(double) * std::size_t(plane));
      kf0 = k0 + 1;
    }
    auto zfaces = [&](int ka, int kb, FaceFn fn) {  // face planes ka..kb inclusive
      if (ka > kb) return;
      const std::ptrdiff_t R0 = gidx(s0, s1, ka), R1 = gidx(s0 + n0 - 1, s1 + n1 - 1, kb) + 1;
      fn(fa[2], R0 - wb, R0 - base, R1 - R0);
    };
    int ka = kf0, kb = k1;
    if (ka == 0 && (bottom_loss || wb_walls)) {
      fa[2].in_off = 0;  // the gas cell above the plate is the face's upper cell
      fa[2].plate = true;
      fa[2].e_wall = m_model.bottom.restitution;
      fa[2].mirror = -1;
      zfaces(0, 0, bottom_loss ? wall_face : face[2]);
      fa[2].mirror = 0;
      ka = 1;
    }
    const bool top_here = kb == nzg && (top_loss || wb_walls);
    if (top_here) --kb;
    zfaces(ka, kb, face[2]);
    if (top_here) {
      fa[2].in_off = -st[2];  // the gas cell below the ceiling
      fa[2].plate = false;
      fa[2].e_wall = m_model.top.restitution;
      fa[2].mirror = 1;
      zfaces(nzg, nzg, top_loss ? wall_face : face[2]);
      fa[2].mirror = 0;
    }
    if (act[0]) {
      const std::ptrdiff_t R0 = gidx(s0, s1, k0), R1 = gidx(s0 + n0, s1 + n1 - 1, k1 - 1) + 1;
      face[0](fa[0], R0 - wb, R0 - base, R1 - R0);
    }
    if (act[1]) {
      const std::ptrdiff_t R0 = gidx(s0, s1, k0), R1 = gidx(s0 + n0 - 1, s1 + n1, k1 - 1) + 1;
      face[1](fa[1], R0 - wb, R0 - base, R1 - R0);
    }
    // Differences of the slab's fluxes over its flat range, then its owned rows into the output.
    {
      const std::ptrdiff_t G0 = gidx(s0, s1, k0), G1 = gidx(s0 + n0 - 1, s1 + n1 - 1, k1 - 1) + 1;
      sum(sa, G0 - wb, G0 - base, G1 - G0);
    }
    if (one_run) {
      const std::ptrdiff_t g = gidx(s0, s1, k0);
      interleave_run(sa.R, g - base, rhs, std::ptrdiff_t(b.owned_index(s0, s1, k0)), k1 - k0);
    } else {
      for (int k = k0; k < k1; ++k)
        for (int j = s1; j < s1 + n1; ++j) {
          const std::ptrdiff_t g = gidx(s0, j, k);
          interleave_run(sa.R, g - base, rhs, std::ptrdiff_t(b.owned_index(s0, j, k)), n0);
        }
    }
  }
}

void add_contact_pressure(const Box& b, const double* u, const ModelParams& m, const Closures& cl, double* rhs,
                          std::vector<double>& pcs) {
  if (!cl.contact()) return;
  const std::array<double, 3> id{0.5 / m.spacing[0], 0.5 / m.spacing[1], 0.5 / m.spacing[2]};
  // p_c of every ghosted cell once (one division each), then the owned cells' central differences.
  pcs.resize(b.ghost_cells());
  for (std::size_t g = 0; g < pcs.size(); ++g) pcs[g] = cl.contact_pressure(Closures::solid_fraction(u[ndof * g]));
  const auto pc = [&](std::size_t g) { return pcs[g]; };
  for (int k = b.start[2]; k < b.start[2] + b.size[2]; ++k)
    for (int j = b.start[1]; j < b.start[1] + b.size[1]; ++j)
      for (int i = b.start[0]; i < b.start[0] + b.size[0]; ++i) {
        const std::size_t g = b.ghost_index(i, j, k);
        const double* U = u + ndof * g;
        double* R = rhs + ndof * b.owned_index(i, j, k);
        const double in = 1.0 / std::max(U[0], m.density_floor);
        for (int d = 0; d < 3; ++d) {
          if (!b.active(d)) continue;
          const std::size_t s = std::size_t(b.stride(d));
          const double grad = (pc(g + s) - pc(g - s)) * id[d];
          R[1 + d] -= grad;
          R[4] -= U[1 + d] * in * grad;
        }
      }
}

void RhsKernel::evaluate(const Box& b, const double* u, double g_eff, double* rhs, bool lid) {
  if (m_variant == RhsVariant::reference) {
    m_reference.evaluate(b, u, g_eff, rhs, lid);
  } else {
    primitives(b, u);
    fluxes(b, u, g_eff, rhs, lid);
  }
  add_contact_pressure(b, u, m_model, m_closures, rhs, m_contact);
}

}  // namespace continuum
