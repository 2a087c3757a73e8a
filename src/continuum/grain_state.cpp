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

std::vector<double> grain_state(std::span<const Grain> grains, const GrainGrid& g, std::uint64_t first,
                                std::uint64_t count) {
  const double lx = g.nx * g.dx, ly = g.ny * g.dy, height = g.nz * g.dz;
  const std::uint64_t columns = std::uint64_t(g.nx) * std::uint64_t(g.ny);
  const std::uint64_t cells = columns * std::uint64_t(g.nz);
  if (first + count > cells) throw core::Error("grain_state: the range lies outside the grid");
  // Grains per column, sorted by height (the windows), and the column of each.
  std::vector<std::vector<Grain>> column(columns);
  Moments all;
  for (const Grain& q : grains) {
    if (!(q.z >= 0.5 - 1e-9 && q.z <= height - 0.5 + 1e-9))
      throw core::Error("a grain at height " + std::to_string(q.z) +
                        " sigma above the plate lies outside the grid's 0.5 to " + std::to_string(height - 0.5) +
                        " sigma");
    const double x = q.x - lx * std::floor(q.x / lx), y = q.y - ly * std::floor(q.y / ly);
    const int i = std::min(g.nx - 1, int(x / g.dx)), j = std::min(g.ny - 1, int(y / g.dy));
    column[std::size_t(i) + std::size_t(g.nx) * std::size_t(j)].push_back(q);
    all.add(q);
  }
  for (auto& c : column) std::sort(c.begin(), c.end(), [](const Grain& a, const Grain& b) { return a.z < b.z; });
  std::vector<Moments> whole(columns);
  for (std::uint64_t c = 0; c < columns; ++c)
    for (const Grain& q : column[c]) whole[c].add(q);

  const double volume = g.dx * g.dy * g.dz;
  std::vector<double> out(count * ndof);
  for (std::uint64_t cell = first; cell < first + count; ++cell) {
    const std::uint64_t c = cell % columns, k = cell / columns;
    const double lo = double(k) * g.dz, hi = lo + g.dz, mid = lo + 0.5 * g.dz;
    const auto& list = column[c];
    double mass = 0;  // grains whose sphere reaches the plane [lo, hi]
    auto from = std::lower_bound(list.begin(), list.end(), lo - 0.5, [](const Grain& a, double z) { return a.z < z; });
    for (auto it = from; it != list.end() && it->z < hi + 0.5; ++it) mass += sphere_slab_fraction(it->z, lo, hi);
    Moments m;
    auto w0 =
        std::lower_bound(list.begin(), list.end(), mid - g.window, [](const Grain& a, double z) { return a.z < z; });
    for (auto it = w0; it != list.end() && it->z <= mid + g.window; ++it) m.add(*it);
    if (m.w < 2) m = whole[c];
    if (m.w < 2) m = all;
    Primitive p;
    p.n = g.density_floor + mass / volume;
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
