#pragma once
// The semi-discrete right-hand side dU/dt = -div F(U) + S(U, t) on one rank's block (pure; no MPI, no
// PETSc): a cell-centred finite-volume form of the Jenkins-Richman equations (physics.md §A.2)
//
//   d_t n + div(n u)                                  = 0
//   d_t (n u) + div(n u u + p I - tau)                = -n g_eff z
//   d_t E + div((E + p) u - tau.u + q)                = -g_eff n u_z - gamma,   E = n(|u|^2/2 + 3T/2)
//   tau = mu (grad u + grad u^T) + (lambda - 2 mu/3) (div u) I,   q = -kappa grad T
//
// on a uniform grid. Each face flux is computed once and used with opposite signs by its two cells, so
// mass, momentum and energy are conserved to round-off (the only non-conservative terms are the gravity
// and cooling sources). Face values are averages of the two cells (central, second order); normal
// derivatives are compact differences across the face, tangential derivatives the average of the two
// cells' central differences (the "box" stencil). Options for the inviscid part: Rusanov (first order,
// upwind dissipation a|dU|/2) and MUSCL-Rusanov (second order, limited reconstruction of n, u, T).
//
// The per-cell arithmetic is the same whatever the decomposition, so a run gives bit-identical fields
// on any number of ranks.
//
// Implementation (docs/continuum.md, "RHS kernel"): the per-cell closures are evaluated once per cell
// and stage into structure-of-arrays work arrays holding a window of z planes (the current slab and
// the two planes on either side), filled just before use so they stay in cache; the face fluxes of each direction are
// computed by branch-free loops over contiguous runs of the ghosted layout (one template instance per scheme, the
// scheme's branches outside the loop), slab by slab in z (x and y fluxes per slab, z fluxes in a
// buffer whose top plane becomes the next slab's bottom), and the flux differences are taken while the slab's fluxes
// are in cache. Every value is computed with the same operations in the same order as the face-by-face reference
// (rhs_reference.hpp), so the result is the same to the bit; the loops vectorise, and on processors
// with AVX2 / AVX-512 the same loops run in clones compiled for them (IEEE operations give the same
// bits at any vector width; -ffp-contract=off forbids fused multiply-adds).
#include <vector>

#include "continuum/kernels/closures.hpp"
#include "continuum/kernels/grid_box.hpp"
#include "continuum/kernels/model.hpp"
#include "continuum/rhs_reference.hpp"
#include "continuum/ring_buffer.hpp"

namespace continuum {

// Which implementation evaluate() runs: the face-by-face reference, or the vectorised kernel compiled
// for the baseline ISA (SSE2), AVX2 or AVX-512. All give the same bits; `best` picks the widest the
// processor supports.
enum class RhsVariant { reference, portable, avx2, avx512, best };
const char* rhs_variant_name(RhsVariant v);
bool rhs_variant_supported(RhsVariant v);

// The contact pressure's force (ClosureParams::contact_pressure; nothing when it is off), added to the
// owned block's rhs: -grad p_c in the momentum and its work on the mean flow, -u . grad p_c, in the
// energy, so that the temperature does not see it (an elastic stress whose energy is stored in the
// contacts, not in the grains' fluctuations). grad p_c is the central difference of the cells' p_c, i.e.
// the difference of face values (p_L + p_R)/2: momentum is conserved on periodic directions; at a wall
// the mirrored ghost makes the wall push with the first cell's p_c. Computed from the raw n of the
// ghosted block (wall ghosts filled), after either kernel, so that they stay the same bits. `scratch` holds
// the ghosted cells' p_c.
void add_contact_pressure(const Box& box, const double* u_ghosted, const ModelParams& model, const Closures& cl,
                          double* rhs_owned, std::vector<double>& scratch);

class RhsKernel {
 public:
  explicit RhsKernel(const ModelParams& model, RhsVariant variant = RhsVariant::best);

  // u_ghosted: the ghosted block (wall ghosts filled, see boundary.hpp); rhs_owned: the owned block
  // (ndof per cell). g_eff: effective gravity along -z [g] at the stage time. `lid`: the box's top is
  // the solver's lid below the ceiling (an adiabatic wall: no inelastic-wall loss there).
  void evaluate(const Box& box, const double* u_ghosted, double g_eff, double* rhs_owned, bool lid = false);

  const ModelParams& model() const { return m_model; }
  const Closures& closures() const { return m_closures; }
  RhsVariant variant() const { return m_variant; }
  void set_variant(RhsVariant v);  // `best` resolves to the widest supported; unsupported is an error

  // Ghost width the scheme needs (1 for central/Rusanov, 2 for MUSCL).
  static int stencil_width(FluxScheme f) { return f == FluxScheme::muscl || f == FluxScheme::muscl_z ? 2 : 1; }

 private:
  void primitives(const Box& box, const double* u);
  void fluxes(const Box& box, const double* u, double g_eff, double* rhs, bool lid);

  ModelParams m_model;
  Closures m_closures;
  RhsVariant m_variant = RhsVariant::portable;
  ReferenceRhsKernel m_reference;
  // Workspace (structure of arrays): primitives and capped coefficients of a window of z planes, each
  // in a mirrored ring (the window slides without being copied). Order: n, ux, uy, uz, T, p, E, mu,
  // lambda, kappa, gamma, raw n and n u_z (the gravity source), c (sound speed, not for central).
  enum Slot { kN, kUx, kUy, kUz, kT, kP, kE, kMu, kLam, kKap, kGam, kRho, kMz, kC, kSlots };
  MirroredRing m_work[kSlots];
  // Face fluxes of one slab, ndof arrays per direction, indexed by the ghosted index of the face's
  // upper cell minus the slab's first ghosted index; z holds one plane more (the slab's top faces).
  std::vector<double> m_flux[3][ndof];
  std::vector<double> m_sum[ndof];  // -div F + S of one slab, same indexing (then interleaved out)
  std::vector<double> m_contact;    // the ghosted cells' contact pressure (add_contact_pressure)
};

}  // namespace continuum
