#pragma once
// The floors applied after every step (pure kernel): a cell with n < n_floor is reset to n_floor at
// rest with T = T_floor; a cell faster than u_max (if u_max > 0) is slowed to it, its internal energy
// kept; a cell with T < T_floor gets the energy that raises it to T_floor, a cell with T > T_max (if
// T_max > 0) loses the energy above T_max. What the floors add is returned (energy_added, mass_added) so
// the driver can report it (docs/continuum.md: its effect on the observables); what the two ceilings
// remove is not summed (in the near vacuum's ejecta of an MD start it reaches ~1e20, beyond the exact
// sums' range; docs/continuum.md "From the MD's state"), only counted: temperature_cells (with the T
// floor's), speed_cells and speed_seen.
#include "continuum/kernels/grid_box.hpp"
#include "continuum/kernels/model.hpp"
#include "core/exact_sum.hpp"

namespace continuum {

struct FloorReport {
  // Sums over cells of the added n and E (times the cell volume: the caller's job), exact in fixed point:
  // the same totals on any rank count.
  core::ExactSum mass_added, energy_added;
  long long density_cells = 0, temperature_cells = 0;  // clipped cells (temperature: floor or ceiling)
  long long speed_cells = 0;                           // cells slowed to the speed ceiling
  double speed_seen = 0;                               // the fastest of them, before (a maximum: exact)
  long long runaway_terms = 0;                         // terms beyond runaway_term, counted, not summed
  long long negative_cells = 0;  // of which with n < 0 or T < 0: a positivity failure of the scheme itself
  // T < 0 in the near-vacuum (n < vacuum_factor n_floor), counted apart from negative_cells: there the
  // atmosphere falls ballistically and cold, its kinetic energy ~100-1000 times its internal energy
  // 1.5 n T_floor, and a total-energy update's truncation error in E - |m|^2/(2n) exceeds the internal
  // part (docs/continuum.md "Hard cases": measured deficits below 4 x 1.5 n T_floor).
  long long vacuum_negative_cells = 0;
};

// A FloorReport summed over ranks (Solver::floors_total), the added mass and energy times the cell volume.
struct FloorTotals {
  double mass_added = 0, energy_added = 0;
  long long density_cells = 0, temperature_cells = 0, negative_cells = 0, vacuum_negative_cells = 0;
  long long speed_cells = 0;
  double speed_seen = 0;
  long long runaway_terms = 0;
};

// A floor's term larger than this (per unit cell volume; the dense layer holds ~3 m g sigma per sigma^3) is
// a runaway cell's, not summed (enforce_floors).
inline constexpr double runaway_term = 1e6;

inline constexpr double vacuum_factor = 10.0;
// Below this density a cell is near-vacuum atmosphere (the raw-negative split, the conservative floor).
inline double vacuum_density(const ModelParams& m) {
  return vacuum_factor * m.density_floor;
}

// u_owned: the owned block, ndof per cell. Modified in place.
FloorReport enforce_floors(const Box& box, const ModelParams& model, double* u_owned);

// What a step may leave behind (before the floors): every value finite and the solid fraction at most 1
// (n <= 6/pi, more grains than space). A step whose result has a cell outside is rejected and redone at
// half the step (Solver::step, -cont_step_retries; docs/continuum.md "Rejected steps"): the one collapse
// seen (a stripe's cold free surface, n ~ 1e36 within one step) was an instability of that step's size.
// Negative n or T is not a rejection: the floors repair them, and at a cold, fast-moving dense base they
// occur at any step size (T at the floor, its internal energy ~2.5e-5 of the kinetic).
inline constexpr double admissible_density = 6.0 / 3.14159265358979323846;
// Cells of the first `cells` (ndof values each) that are not admissible.
std::size_t inadmissible_cells(std::size_t cells, const double* u);

}  // namespace continuum
