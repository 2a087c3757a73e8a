#pragma once
// The discrete model's settings shared by every kernel (RHS, boundary, time-step limits, clipping), and
// the conversion between conserved and primitive variables with the dilute-region treatment.
//
// Conserved variables per cell, in this order (the DMDA's 5 degrees of freedom, interleaved):
//   U = (n, n u_x, n u_y, n u_z, E),  E = n (|u|^2/2 + 3T/2)   [m = 1, so mass density = n]
// Primitive variables: n, u, T. The frame is the plate's (walls fixed at z = 0 and z = L_z, effective
// gravity g_eff(t) = g (1 - Gamma sin(omega t)), see docs/continuum.md).
//
// Dilute-region treatment (docs/continuum.md, "Dilute region and dense layer"):
//  * density floor n_floor: closures and velocities use max(n, n_floor); after each step a cell below
//    the floor is reset to it (the added mass is counted and reported);
//  * temperature floor T_floor, likewise, and a temperature ceiling T_max (clipping after each step,
//    the clipped cells counted; the energy it removes is not summed, positivity.hpp): in the near-vacuum above the
//    layer any energy flux gives an unbounded T = (E - n u^2/2)/(3n/2), the sound speed with it, and the step
//    collapses;
//  * speed ceiling u_max (off by default): after each step a cell faster than u_max is slowed to it,
//    its internal energy kept (the cells and the fastest speed met are counted): ejecta of
//    the near vacuum (n ~ 1e-8 - 1e-6 reaching |u| ~ 1e7 within a step or a few) otherwise collapse the
//    advective step (docs/continuum.md "From the MD's state");
//  * diffusivity cap D_max on the kinetic (1/G) parts of mu and kappa: mu_k <= n D_max and
//    kappa_k <= (3/2) n D_max, i.e. their kinematic viscosity and thermal diffusivity are capped at
//    D_max [sigma sqrt(g sigma)]. They are what diverges where n -> 0 (mu_k/n ~ sqrt(T)/n; the
//    continuum equations do not hold in that Knudsen gas anyway) and what collapses the explicit step.
//    The collisional parts (and lambda, which is purely collisional) are never capped: they carry the
//    dense layer's transport (mu/n up to ~40 sqrt(T) near nu_max), and capping them changes z_cm(t) by
//    0.5 sigma (docs/continuum.md). D_max <= 0 switches the cap off.
#include <algorithm>
#include <array>
#include <cmath>

#include "continuum/kernels/closures.hpp"

namespace continuum {

inline constexpr int ndof = 5;  // n, n u_x, n u_y, n u_z, E

enum class TangentialBC { free_slip, no_slip };
enum class ThermalBC { adiabatic, inelastic, thermal };
// muscl_z: MUSCL-Rusanov across horizontal planes (z faces: the free surface and the impact shock),
// central across vertical ones (x, y faces).
enum class FluxScheme { central, rusanov, muscl, muscl_z };
enum class Limiter { minmod, mc, van_leer, none };  // none: unlimited central slope (Fromm)

struct WallBC {
  TangentialBC tangential = TangentialBC::free_slip;
  ThermalBC thermal = ThermalBC::adiabatic;
  double restitution = 0.7;  // e_w, for ThermalBC::inelastic
  double temperature = 1.0;  // T_w, for ThermalBC::thermal
};

struct ModelParams {
  ClosureParams closures;
  std::array<double, 3> spacing{2.0, 2.0, 0.5};  // cell edges dx, dy, dz [sigma]
  bool walls = true;   // z bounded by the plate (bottom) and the ceiling (top); false: periodic z
  WallBC bottom, top;  // plate and ceiling conditions
  FluxScheme flux = FluxScheme::muscl_z;
  double lateral_dissipation = 1.0 / 32.0;  // muscl_z: fourth-difference coefficient on x, y faces
  double lateral_shock = 0.5;               // muscl_z: second-difference coefficient k2 (density sensor)
  Limiter limiter = Limiter::mc;            // FluxScheme::muscl only
  double density_floor = 1e-9;              // n_floor [1/sigma^3]
  double temperature_floor = 1e-6;          // T_floor [m g sigma]
  double temperature_max = 0;               // T_max [m g sigma]: temperatures above are clipped; <= 0: no clip
  double speed_max = 0;                     // u_max [sqrt(g sigma)]: faster cells slowed to it; <= 0: no clip
  double diffusivity_max = 0;               // D_max [sigma sqrt(g sigma)]; <= 0: no cap
  bool cooling = true;                      // collisional cooling gamma (off only in verification tests)
  // Work of gravity in the energy equation: `cell` (default), -g_eff (n u_z) of the cell, or `face`, -g_eff
  // times the mean of the mass fluxes through the cell's two z faces, so that the potential energy the
  // mass fluxes move is exactly the work charged (E + n g z conserved to round-off whatever the flux's
  // dissipation), at the price of moving energy between the internal and the mechanical parts, which
  // drives the cold atmosphere's T below 0 (docs/continuum.md "Hydrostatic layers and the work of gravity").
  enum class GravityWork { cell, face } gravity_work = GravityWork::cell;
  // Well-balanced z faces of the MUSCL fluxes (-cont_hydrostatic_reconstruction): each side's face
  // pressure is the discrete hydrostatic profile through its cell, p_c -+ g_eff dz n_c / 2, plus the
  // limited slope of the deviations from it; the face density is the one with that pressure at the
  // reconstructed T; at the walls the ghost side takes the inside's density and pressure. A layer at rest
  // in the discrete equilibrium p_{k+1} - p_k = -g dz (n_k + n_{k+1})/2 (uniform T) then has zero
  // fluxes but the pressure, which balances -g n_k exactly (docs/continuum.md "Hydrostatic layers").
  bool hydrostatic_reconstruction = false;
};

// Primitive state of one cell with the floors applied, plus its transport coefficients (capped).
struct Primitive {
  double n = 0, ux = 0, uy = 0, uz = 0, T = 0;
};

inline Primitive to_primitive(const double* U, const ModelParams& m) {
  Primitive w;
  w.n = std::max(U[0], m.density_floor);
  const double in = 1.0 / w.n;
  w.ux = U[1] * in;
  w.uy = U[2] * in;
  w.uz = U[3] * in;
  const double kin = 0.5 * (w.ux * w.ux + w.uy * w.uy + w.uz * w.uz);
  w.T = std::max((2.0 / 3.0) * (U[4] * in - kin), m.temperature_floor);
  return w;
}

inline void to_conserved(const Primitive& w, double* U) {
  U[0] = w.n;
  U[1] = w.n * w.ux;
  U[2] = w.n * w.uy;
  U[3] = w.n * w.uz;
  U[4] = w.n * (0.5 * (w.ux * w.ux + w.uy * w.uy + w.uz * w.uz) + 1.5 * w.T);
}

// Applies the diffusivity cap to transport coefficients evaluated at density n.
// Caps the kinetic parts of mu and kappa (Coefficients::mu_kinetic, kappa_kinetic) evaluated at density
// n; the collisional parts, which carry the dense layer's viscosity and conduction, are left alone.
// Written with selects (no branches on the data) so that the per-cell loops vectorise.
inline void cap_diffusivities(Coefficients& c, double n, const ModelParams& m) {
  if (m.diffusivity_max <= 0) return;
  const double d = n * m.diffusivity_max;
  c.mu = c.mu_kinetic > d ? c.mu - (c.mu_kinetic - d) : c.mu;
  c.kappa = c.kappa_kinetic > 1.5 * d ? c.kappa - (c.kappa_kinetic - 1.5 * d) : c.kappa;
}

}  // namespace continuum
