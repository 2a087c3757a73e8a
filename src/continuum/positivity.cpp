#include "continuum/positivity.hpp"

#include <algorithm>
#include <cmath>

namespace continuum {

FloorReport enforce_floors(const Box& b, const ModelParams& m, double* u) {
  FloorReport r;
  // A term of the floors' sums beyond runaway_term (a near-vacuum ejecta cell's energy, ~1e20 in an MD
  // start) is counted, not summed: the exact sums' range is 2^46 for the whole run.
  auto tally = [&](core::ExactSum& sum, double x) {
    if (std::abs(x) <= runaway_term)
      sum.add(x);
    else
      ++r.runaway_terms;
  };
  const std::size_t n = b.owned_cells();
  for (std::size_t c = 0; c < n; ++c) {
    double* U = u + ndof * c;
    if (!(U[0] > 0)) ++r.negative_cells;
    if (!(U[0] >= m.density_floor)) {  // also a NaN density
      const double e_new = 1.5 * m.density_floor * m.temperature_floor;
      tally(r.mass_added, m.density_floor - U[0]);
      tally(r.energy_added, e_new - U[4]);
      ++r.density_cells;
      U[0] = m.density_floor;
      U[1] = U[2] = U[3] = 0.0;
      U[4] = e_new;
      continue;
    }
    double kin = 0.5 * (U[1] * U[1] + U[2] * U[2] + U[3] * U[3]) / U[0];
    if (m.speed_max > 0 && kin > 0.5 * U[0] * m.speed_max * m.speed_max) {  // |u| > u_max
      const double s = m.speed_max / std::sqrt(2.0 * kin / U[0]);
      for (int d = 1; d < 4; ++d) U[d] *= s;
      const double kin_new = 0.5 * (U[1] * U[1] + U[2] * U[2] + U[3] * U[3]) / U[0];
      // The internal energy kept; the kinetic energy removed is not summed (ejecta reach |u| ~ 1e10, beyond
      // the exact sums' range): the cells and the fastest speed met are reported instead.
      U[4] += kin_new - kin;
      ++r.speed_cells;
      r.speed_seen = std::max(r.speed_seen, m.speed_max / s);
      kin = kin_new;
    }
    const double e_min = kin + 1.5 * U[0] * m.temperature_floor;
    if (!(U[4] >= kin)) ++(U[0] < vacuum_density(m) ? r.vacuum_negative_cells : r.negative_cells);
    if (!(U[4] >= e_min)) {
      tally(r.energy_added, e_min - U[4]);
      ++r.temperature_cells;
      U[4] = e_min;
    } else if (m.temperature_max > 0) {
      const double e_max = kin + 1.5 * U[0] * m.temperature_max;
      if (U[4] > e_max) {  // not summed, as the speed ceiling's (near-vacuum ejecta: beyond the sums' range)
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
