#pragma once
// The floors applied after every step (pure kernel): a cell with n < n_floor is reset to n_floor at
// rest with T = T_floor; a cell with T < T_floor gets the energy that raises it to T_floor, a cell with
// T > T_max (if T_max > 0) loses the energy above T_max. What was added (negative: removed) is returned
// so the driver can report it (docs/continuum.md: its effect on the observables).
#include "continuum/kernels/grid_box.hpp"
#include "continuum/kernels/model.hpp"

namespace continuum {

struct FloorReport {
  double mass_added = 0;    // sum over cells of the added n (times the cell volume: the caller's job)
  double energy_added = 0;  // sum of the added E
  long long density_cells = 0, temperature_cells = 0;  // clipped cells (temperature: floor or ceiling)
  long long negative_cells = 0;  // of which with n < 0 or T < 0: a positivity failure of the scheme itself
  // T < 0 in the near-vacuum (n < vacuum_factor n_floor), counted apart from negative_cells: there the
  // atmosphere falls ballistically and cold, its kinetic energy ~100-1000 times its internal energy
  // 1.5 n T_floor, and a total-energy update's truncation error in E - |m|^2/(2n) exceeds the internal
  // part (docs/continuum.md "Hard cases": measured deficits below 4 x 1.5 n T_floor).
  long long vacuum_negative_cells = 0;
};

inline constexpr double vacuum_factor = 10.0;
// Below this density a cell is near-vacuum atmosphere (the raw-negative split, the conservative floor).
inline double vacuum_density(const ModelParams& m) {
  return vacuum_factor * m.density_floor;
}

// u_owned: the owned block, ndof per cell. Modified in place.
FloorReport enforce_floors(const Box& box, const ModelParams& model, double* u_owned);

}  // namespace continuum
