#pragma once
// Pieces of the face fluxes (pure, inline): slope limiters for the MUSCL reconstruction, the inviscid
// (Euler) flux of a state normal to a face, and the Rusanov (local Lax-Friedrichs) flux.
//
// The inviscid flux of direction d for the conserved U = (n, n u, E):
//   F_d(U) = (n u_d,  n u_d u + p e_d,  (E + p) u_d)
// Rusanov: F = (F_d(U_L) + F_d(U_R))/2 - a (U_R - U_L)/2, a = max(|u_d| + c) over the two states.
// always_inline: the RHS's vectorised face loops need them inlined (a call stops vectorisation).
#include <algorithm>
#include <cmath>

#include "continuum/kernels/model.hpp"

namespace continuum {

// Limited slope from the backward difference a and the forward difference b (per unit cell).
inline double limited_slope(double a, double b, Limiter lim) {
  if (lim == Limiter::none) return 0.5 * (a + b);
  if (a * b <= 0) return 0.0;
  switch (lim) {
    case Limiter::minmod:
      return std::fabs(a) < std::fabs(b) ? a : b;
    case Limiter::mc: {
      const double s = a > 0 ? 1.0 : -1.0;
      return s * std::min({2.0 * std::fabs(a), 2.0 * std::fabs(b), 0.5 * std::fabs(a + b)});
    }
    case Limiter::van_leer:
      return 2.0 * a * b / (a + b);
    case Limiter::none:
      break;
  }
  return 0.0;
}

// A state at a face: primitive values and what the inviscid flux needs.
struct FaceState {
  double n, u[3], T, p, E, c;
};

// A reconstructed face state with the sound speed c of its cell (the wave-speed estimate of the
// Rusanov flux; the pressure is that of the reconstructed n, T).
[[gnu::always_inline]] inline FaceState face_state(double n, double ux, double uy, double uz, double T,
                                                   const Closures& cl, double c) {
  FaceState s;
  s.n = n;
  s.u[0] = ux;
  s.u[1] = uy;
  s.u[2] = uz;
  s.T = T;
  s.p = cl.pressure(n, T);
  s.E = n * (0.5 * (ux * ux + uy * uy + uz * uz) + 1.5 * T);
  s.c = c;
  return s;
}

// F_d(U) of one state, added with weight w into F[0..4].
[[gnu::always_inline]] inline void add_euler_flux(const FaceState& s, int d, double w, double* F) {
  const double mflux = s.n * s.u[d];
  F[0] += w * mflux;
  F[1] += w * (mflux * s.u[0] + (d == 0 ? s.p : 0.0));
  F[2] += w * (mflux * s.u[1] + (d == 1 ? s.p : 0.0));
  F[3] += w * (mflux * s.u[2] + (d == 2 ? s.p : 0.0));
  F[4] += w * ((s.E + s.p) * s.u[d]);
}

// Rusanov flux between the left and right states of a face of direction d, written into F[0..4].
[[gnu::always_inline]] inline void rusanov_flux(const FaceState& L, const FaceState& R, int d, double* F) {
  for (int c = 0; c < ndof; ++c) F[c] = 0.0;
  add_euler_flux(L, d, 0.5, F);
  add_euler_flux(R, d, 0.5, F);
  const double a = std::max(std::fabs(L.u[d]) + L.c, std::fabs(R.u[d]) + R.c);
  F[0] -= 0.5 * a * (R.n - L.n);
  F[1] -= 0.5 * a * (R.n * R.u[0] - L.n * L.u[0]);
  F[2] -= 0.5 * a * (R.n * R.u[1] - L.n * L.u[1]);
  F[3] -= 0.5 * a * (R.n * R.u[2] - L.n * L.u[2]);
  F[4] -= 0.5 * a * (R.E - L.E);
}

}  // namespace continuum
