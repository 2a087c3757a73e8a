#include "continuum/grain_state.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "continuum/kernels/model.hpp"
#include "core/error.hpp"

namespace continuum {

double sphere_slab_fraction(double zc, double a, double b) {
  // Volume below height s of a sphere of radius r: pi (r^2 d - d^3 / 3) + 2 pi r^3 / 3 with d = s - zc
  // clamped to [-r, r]; divided by the sphere's 4 pi r^3 / 3: (3 d / r - (d / r)^3 + 2) / 4.
  constexpr double r = 0.5;
  auto below = [&](double s) {
    const double d = std::clamp((s - zc) / r, -1.0, 1.0);
    return 0.25 * (3.0 * d - d * d * d + 2.0);
  };
  return below(b) - below(a);
}

int smoothing_passes(double smoothing, double dz) {
  return smoothing > 0 ? int(std::lround(2.0 * (smoothing / dz) * (smoothing / dz))) : 0;
}

std::vector<double> grain_state(std::span<const Grain> grains, const GrainGrid& g, std::uint64_t first,
                                std::uint64_t count) {
  const double lx = g.nx * g.dx, ly = g.ny * g.dy, height = g.nz * g.dz;
  const std::uint64_t columns = std::uint64_t(g.nx) * std::uint64_t(g.ny);
  const std::uint64_t cells = columns * std::uint64_t(g.nz);
  if (first + count > cells) throw core::Error("grain_state: the range lies outside the grid");
  double zmax = 0;
  for (const Grain& q : grains) {
    if (!(q.z >= 0.5 - 1e-9 && q.z <= height - 0.5 + 1e-9))
      throw core::Error("a grain at height " + std::to_string(q.z) +
                        " sigma above the plate lies outside the grid's 0.5 to " + std::to_string(height - 0.5) +
                        " sigma");
    zmax = std::max(zmax, q.z);
  }
  // Only the planes the grains and the filter can reach are stored: up to the highest sphere's top plus one
  // plane per pass plus one (which stays empty, so its reflection adds nothing: the same values as the whole
  // column's), so a rank holds ~ndof doubles per cell of the layer, not of the grid.
  const int passes = smoothing_passes(g.smoothing, g.dz);
  const int nz = std::min(g.nz, int(std::floor((zmax + 0.5) / g.dz)) + passes + 2);
  // The grains' mass, momentum and kinetic energy per cell, column-major: sums[(c * nz + k) * ndof + d].
  std::vector<double> sums(columns * std::uint64_t(nz) * ndof, 0.0);
  // The fractions of a sphere at coordinate c between the faces of cells 0..n-1 of edge d (periodic: the
  // part across the box's edge is counted where it falls), as (cell, fraction).
  auto spread = [](double c, double d, int n, bool periodic, std::vector<std::pair<int, double>>& out) {
    out.clear();
    const int lo = int(std::floor((c - 0.5) / d)), hi = int(std::floor((c + 0.5) / d));
    for (int i = lo; i <= hi; ++i) {
      const double f = sphere_slab_fraction(c, i * d, (i + 1) * d);
      if (f <= 0) continue;
      const int w = periodic ? ((i % n) + n) % n : std::clamp(i, 0, n - 1);
      out.emplace_back(w, f);
    }
  };
  std::vector<std::pair<int, double>> fx, fy, fz;
  for (const Grain& q : grains) {
    const double x = q.x - lx * std::floor(q.x / lx), y = q.y - ly * std::floor(q.y / ly);
    const double v[ndof] = {1.0, q.vx, q.vy, q.vz, 0.5 * (q.vx * q.vx + q.vy * q.vy + q.vz * q.vz)};
    spread(x, g.dx, g.nx, true, fx);
    spread(y, g.dy, g.ny, true, fy);
    spread(q.z, g.dz, nz, false, fz);
    for (auto [jj, wy] : fy)
      for (auto [ii, wx] : fx)
        for (auto [kk, wz] : fz) {
          double* s =
              &sums[((std::size_t(ii) + std::size_t(g.nx) * std::size_t(jj)) * std::size_t(nz) + std::size_t(kk)) *
                    ndof];
          const double w = wx * wy * wz;
          for (int d = 0; d < ndof; ++d) s[d] += w * v[d];
        }
  }
  // The vertical filter, column by column, on all five sums alike (reflecting ends: every total is kept).
  std::vector<double> tmp(std::size_t(nz) * ndof);
  for (std::uint64_t c = 0; c < columns && nz > 1; ++c) {
    double* m = &sums[c * std::uint64_t(nz) * ndof];
    for (int p = 0; p < passes; ++p) {
      for (int k = 0; k < nz; ++k)
        for (int d = 0; d < ndof; ++d) {
          const double below = m[std::max(k - 1, 0) * ndof + d], above = m[std::min(k + 1, nz - 1) * ndof + d];
          tmp[std::size_t(k) * ndof + d] = 0.25 * (below + 2.0 * m[k * ndof + d] + above);
        }
      std::copy(tmp.begin(), tmp.end(), m);
    }
  }
  // Detached mass (min_density > 0): a column's layer is its cells from the plate (or from its first cell
  // holding at least min_density grains per unit volume) up to below the first that holds less; the sums
  // above (a sphere's edge just across a face, the filter's tails, lone grains flying above the layer:
  // blobs and fringes in the near vacuum, where an MD start's first steps can throw tenuous ejecta at
  // |u| ~ 1e7, docs/continuum.md "From the MD's state") go into the layer's top cell. Moves of sums: every
  // column's totals are kept, and a merged cell's temperature stays >= 0 (the kinetic energy of summed
  // momenta is at most the sum of theirs). A column with no such cell keeps its sums where they are.
  if (g.min_density > 0) {
    const double m_min = g.min_density * g.dx * g.dy * g.dz;
    auto move = [](double* m, int from, int to) {
      for (int d = 0; d < ndof; ++d) {
        m[to * ndof + d] += m[from * ndof + d];
        m[from * ndof + d] = 0;
      }
    };
    for (std::uint64_t c = 0; c < columns; ++c) {
      double* m = &sums[c * std::uint64_t(nz) * ndof];
      int top = 0;  // the first light cell from the plate up: the layer ends below it
      while (top < nz && m[top * ndof] >= m_min) ++top;
      if (top == 0) {  // a light plate cell: the layer starts at the column's first heavy cell
        int base = 0;
        while (base < nz && m[base * ndof] < m_min) ++base;
        if (base == nz) continue;  // no heavy cell: the column keeps its sums
        for (int k = 0; k < base; ++k) move(m, k, base);
        top = base + 1;
        while (top < nz && m[top * ndof] >= m_min) ++top;
      }
      for (int k = top; k < nz; ++k) move(m, k, top - 1);
    }
  }
  // Per cell: the grains' sums over the cell volume, plus the floor's atmosphere at rest at T_floor; a cell
  // whose temperature is below T_floor (one grain's velocity: none) is raised to it.
  const double volume = g.dx * g.dy * g.dz;
  std::vector<double> out(count * ndof);
  static constexpr double empty[ndof] = {0, 0, 0, 0, 0};  // the sums above the stored planes
  for (std::uint64_t cell = first; cell < first + count; ++cell) {
    const std::uint64_t c = cell % columns, k = cell / columns;
    const double* s = k < std::uint64_t(nz) ? &sums[(c * std::uint64_t(nz) + k) * ndof] : empty;
    double* U = &out[(cell - first) * ndof];
    U[0] = g.density_floor + s[0] / volume;
    for (int d = 1; d < 4; ++d) U[d] = s[d] / volume;
    const double kin = 0.5 * (U[1] * U[1] + U[2] * U[2] + U[3] * U[3]) / U[0];
    U[4] =
        std::max(s[4] / volume + 1.5 * g.density_floor * g.temperature_floor, kin + 1.5 * U[0] * g.temperature_floor);
  }
  return out;
}

}  // namespace continuum
