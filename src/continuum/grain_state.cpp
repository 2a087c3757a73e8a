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

namespace {

struct Moments {
  double w = 0, vx = 0, vy = 0, vz = 0, v2 = 0;
  void add(const Grain& g) {
    w += 1;
    vx += g.vx;
    vy += g.vy;
    vz += g.vz;
    v2 += g.vx * g.vx + g.vy * g.vy + g.vz * g.vz;
  }
  void add(const Moments& m) {
    w += m.w;
    vx += m.vx;
    vy += m.vy;
    vz += m.vz;
    v2 += m.v2;
  }
};

}  // namespace

int smoothing_passes(double smoothing, double dz) {
  return smoothing > 0 ? int(std::lround(2.0 * (smoothing / dz) * (smoothing / dz))) : 0;
}

std::vector<double> grain_state(std::span<const Grain> grains, const GrainGrid& g, std::uint64_t first,
                                std::uint64_t count) {
  const double lx = g.nx * g.dx, ly = g.ny * g.dy, height = g.nz * g.dz;
  const std::uint64_t columns = std::uint64_t(g.nx) * std::uint64_t(g.ny);
  const std::uint64_t cells = columns * std::uint64_t(g.nz);
  if (first + count > cells) throw core::Error("grain_state: the range lies outside the grid");
  // Grains per column of their centres, sorted by height (the u, T windows), and the density field.
  std::vector<std::vector<Grain>> column(columns);
  std::vector<double> mass(cells, 0.0);  // grains per cell, column-major: mass[c * nz + k]
  Moments all;
  // The fractions of a sphere at coordinate c between the faces of cells 0..n-1 of edge d (periodic: the
  // sphere's image across the box is counted where it falls), as (first cell, fractions).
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
    if (!(q.z >= 0.5 - 1e-9 && q.z <= height - 0.5 + 1e-9))
      throw core::Error("a grain at height " + std::to_string(q.z) +
                        " sigma above the plate lies outside the grid's 0.5 to " + std::to_string(height - 0.5) +
                        " sigma");
    const double x = q.x - lx * std::floor(q.x / lx), y = q.y - ly * std::floor(q.y / ly);
    const int i = std::min(g.nx - 1, int(x / g.dx)), j = std::min(g.ny - 1, int(y / g.dy));
    column[std::size_t(i) + std::size_t(g.nx) * std::size_t(j)].push_back(q);
    all.add(q);
    spread(x, g.dx, g.nx, true, fx);
    spread(y, g.dy, g.ny, true, fy);
    spread(q.z, g.dz, g.nz, false, fz);
    for (auto [jj, wy] : fy)
      for (auto [ii, wx] : fx)
        for (auto [kk, wz] : fz)
          mass[(std::size_t(ii) + std::size_t(g.nx) * std::size_t(jj)) * std::size_t(g.nz) + std::size_t(kk)] +=
              wx * wy * wz;
  }
  // The vertical filter, column by column (reflecting ends: the sum is kept).
  const int passes = smoothing_passes(g.smoothing, g.dz);
  std::vector<double> tmp(std::size_t(g.nz));
  for (std::uint64_t c = 0; c < columns && g.nz > 1; ++c) {
    double* m = &mass[c * std::uint64_t(g.nz)];
    for (int p = 0; p < passes; ++p) {
      for (int k = 0; k < g.nz; ++k) {
        const double below = m[std::max(k - 1, 0)], above = m[std::min(k + 1, g.nz - 1)];
        tmp[std::size_t(k)] = 0.25 * (below + 2.0 * m[k] + above);
      }
      std::copy(tmp.begin(), tmp.end(), m);
    }
  }
  for (auto& c : column) std::sort(c.begin(), c.end(), [](const Grain& a, const Grain& b) { return a.z < b.z; });
  std::vector<Moments> whole(columns);
  for (std::uint64_t c = 0; c < columns; ++c)
    for (const Grain& q : column[c]) whole[c].add(q);

  const double volume = g.dx * g.dy * g.dz;
  std::vector<double> out(count * ndof);
  for (std::uint64_t cell = first; cell < first + count; ++cell) {
    const std::uint64_t c = cell % columns, k = cell / columns;
    const double mid = (double(k) + 0.5) * g.dz;
    const auto& list = column[c];
    Moments m;
    auto w0 =
        std::lower_bound(list.begin(), list.end(), mid - g.window, [](const Grain& a, double z) { return a.z < z; });
    for (auto it = w0; it != list.end() && it->z <= mid + g.window; ++it) m.add(*it);
    if (m.w < 2) m = whole[c];
    if (m.w < 2) m = all;
    Primitive p;
    p.n = g.density_floor + mass[c * std::uint64_t(g.nz) + k] / volume;
    if (m.w > 0) {
      p.ux = m.vx / m.w;
      p.uy = m.vy / m.w;
      p.uz = m.vz / m.w;
      const double u2 = p.ux * p.ux + p.uy * p.uy + p.uz * p.uz;
      p.T = std::max(g.temperature_floor, (m.v2 / m.w - u2) / 3.0);
    } else {
      p.T = g.temperature_floor;
    }
    to_conserved(p, &out[(cell - first) * ndof]);
  }
  return out;
}

}  // namespace continuum
