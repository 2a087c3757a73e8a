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
// Rusanov flux; the pressure is that of the reconstructed n, T). Law: the temperature-dependent
// restitution law (bizon_thermal), else the constant one (Closures::pressure_as).
template <bool Law>
[[gnu::always_inline]] inline FaceState face_state(double n, double ux, double uy, double uz, double T,
                                                   const Closures& cl, double c) {
  FaceState s;
  s.n = n;
  s.u[0] = ux;
  s.u[1] = uy;
  s.u[2] = uz;
  s.T = T;
  s.p = cl.pressure_as<Law>(n, T);
  s.E = n * (0.5 * (ux * ux + uy * uy + uz * uz) + 1.5 * T);
  s.c = c;
  return s;
}

// Hydrostatic (well-balanced) reconstruction of the z faces (-cont_hydrostatic_reconstruction).
// The pressure at a z face seen from cell c: the discrete hydrostatic profile through c, whose
// neighbours would have p_c -+ gdz (n_c + n_nb)/2 (gdz = g_eff dz, g_eff along -z), plus half the
// limited slope of the neighbours' deviations from it (c's own deviation is 0). S = +1: the face above
// c (o = c + 1 across it, q = c - 1); S = -1: the face below c (o = c - 1, q = c + 1). In the discrete
// equilibrium both deviations vanish and the two sides of a face give p_c - gdz n_c/2 = p_o + gdz n_o/2.
template <int S, class Slope>
[[gnu::always_inline]] inline double hydrostatic_face_pressure(double pc, double nc, double po, double no, double pq,
                                                               double nq, double gdz, Slope slope) {
  const double h = 0.5 * gdz;
  const double d_o = (po - pc) + double(S) * h * (nc + no);
  const double d_q = (pq - pc) - double(S) * h * (nc + nq);
  const double sl = S > 0 ? slope(-d_q, d_o) : slope(-d_o, d_q);
  return pc - double(S) * h * nc + double(S) * 0.5 * sl;
}

// The density with pressure p at temperature T: Newton from n0 (p(n) at fixed T is increasing and
// convex, so every iterate stays positive; three steps from the MUSCL value, within O(dz^2) of the root
// in a smooth layer, reach round-off), kept within [n0/2, 2 n0] (far from equilibrium, where three steps
// may not converge). Written out, not a loop: GCC does not vectorise a face loop holding two inner loops.
[[gnu::always_inline]] inline double density_at_pressure(double p, double T, double n0, const Closures& cl) {
  const double n = cl.pressure_newton_step(cl.pressure_newton_step(cl.pressure_newton_step(n0, T, p), T, p), T, p);
  return std::min(std::max(n, 0.5 * n0), 2.0 * n0);
}

// One side's face state: the MUSCL state s with its density and pressure replaced by the hydrostatic
// ones, where the cell's pressure scale height p_c/(|g_eff| n_c) exceeds dz and pf > 0; elsewhere (cold
// or near-vacuum cells, where the extrapolation of a hydrostatic profile is meaningless) s unchanged.
[[gnu::always_inline]] inline FaceState hydrostatic_state(const FaceState& s, double pf, double pc, double nc,
                                                          double gdz, const Closures& cl) {
  const bool ok = pc > std::fabs(gdz) * nc && pf > 0;
  const double n = density_at_pressure(ok ? pf : s.p, s.T, s.n, cl);
  FaceState h = s;
  h.n = ok ? n : s.n;
  h.p = ok ? pf : s.p;
  h.E = ok ? n * (0.5 * (s.u[0] * s.u[0] + s.u[1] * s.u[1] + s.u[2] * s.u[2]) + 1.5 * s.T) : s.E;
  return h;
}

// At a wall face the ghost side takes the inside's density and pressure (its velocity and temperature
// are the mirror reconstruction's), so that no mass crosses the wall and the wall pressure is the
// inside's hydrostatic one. Applied where `on` (selects, no branch: the face loops stay vectorised).
[[gnu::always_inline]] inline void mirror_density(FaceState& ghost, const FaceState& inside, bool on) {
  const double E =
      inside.n * (0.5 * (ghost.u[0] * ghost.u[0] + ghost.u[1] * ghost.u[1] + ghost.u[2] * ghost.u[2]) + 1.5 * ghost.T);
  ghost.n = on ? inside.n : ghost.n;
  ghost.p = on ? inside.p : ghost.p;
  ghost.E = on ? E : ghost.E;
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
