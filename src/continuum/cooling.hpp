#pragma once
// Exact collisional cooling over a time tau (pure kernel): the cooling part of the energy equation,
// dE/dt = -gamma(n, T) with n and u fixed, i.e. (3/2) n dT/dt = -gamma = -K(n) T^{3/2}, has the closed
// form (Haff's law for that cell)
//   T(tau) = T0 / (1 + zeta0 tau / 2)^2,   zeta0 = gamma(n, T0) / ((3/2) n T0),
// so E changes by (3/2) n (T(tau) - T0) = -(3/2) n T0 x (2 + x) / (1 + x)^2 with x = zeta0 tau / 2 (written
// so that a small x loses no digits). It is what the split time stepping (`-cont_cooling split`,
// docs/continuum.md) applies for half a step before and after each explicit step of the rest of the
// equations: the cooling then sets no step limit and adds no time error of its own, whatever its rate.
// n and T are the primitives with the floors (model.hpp: to_primitive), as the RHS's cooling uses them;
// the floors are applied after the step as usual.
#include "continuum/kernels/closures.hpp"
#include "continuum/kernels/grid_box.hpp"
#include "continuum/kernels/model.hpp"

namespace continuum {

// The energy change of one cell, cooled exactly for tau (<= 0; 0 for tau = 0).
inline double exact_cooling_delta(const Primitive& w, const Closures& cl, double tau) {
  const double zeta0 = cl.cooling(w.n, w.T) / (1.5 * w.n * w.T);
  const double x = 0.5 * zeta0 * tau;
  const double q = 1.0 + x;
  return -1.5 * w.n * w.T * (x * (2.0 + x) / (q * q));
}

// u_owned: the owned block, ndof per cell; E of every cell advanced in place.
void cool_exactly(const Box& box, const ModelParams& model, const Closures& cl, double* u_owned, double tau);

}  // namespace continuum
