#include "continuum/positivity.hpp"

#include <cmath>

namespace continuum {

FloorReport enforce_floors(const Box& b, const ModelParams& m, double* u) {
  FloorReport r;
  const std::size_t n = b.owned_cells();
  for (std::size_t c = 0; c < n; ++c) {
    double* U = u + ndof * c;
    if (!(U[0] > 0)) ++r.negative_cells;
    if (!(U[0] >= m.density_floor)) {  // also a NaN density
      const double e_new = 1.5 * m.density_floor * m.temperature_floor;
      r.mass_added.add(m.density_floor - U[0]);
      r.energy_added.add(e_new - U[4]);
      ++r.density_cells;
      U[0] = m.density_floor;
      U[1] = U[2] = U[3] = 0.0;
      U[4] = e_new;
      continue;
    }
    const double kin = 0.5 * (U[1] * U[1] + U[2] * U[2] + U[3] * U[3]) / U[0];
    const double e_min = kin + 1.5 * U[0] * m.temperature_floor;
    if (!(U[4] >= kin)) ++(U[0] < vacuum_density(m) ? r.vacuum_negative_cells : r.negative_cells);
    if (!(U[4] >= e_min)) {
      r.energy_added.add(e_min - U[4]);
      ++r.temperature_cells;
      U[4] = e_min;
    } else if (m.temperature_max > 0) {
      const double e_max = kin + 1.5 * U[0] * m.temperature_max;
      if (U[4] > e_max) {
        r.energy_added.add(e_max - U[4]);
        ++r.temperature_cells;
        U[4] = e_max;
      }
    }
  }
  return r;
}

std::size_t inadmissible_cells(std::size_t cells, const double* u) {
  std::size_t bad = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const double* U = u + ndof * c;
    bool ok = U[0] <= admissible_density;  // false for a NaN density
    for (int d = 0; d < ndof; ++d) ok = ok && std::isfinite(U[d]);
    bad += ok ? 0 : 1;
  }
  return bad;
}

}  // namespace continuum
