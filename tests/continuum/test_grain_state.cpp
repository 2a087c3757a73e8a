// The continuum state made from grains (continuum/grain_state.hpp, -cont_initial_md): the sphere-slab
// weights against quadrature, every column's mass exact, momentum and energy the grains', the temperature
// their velocity variance, and grains outside the grid refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "continuum/grain_state.hpp"
#include "continuum/kernels/model.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace {

constexpr double pi = 3.14159265358979323846;

// Midpoint quadrature of the sphere's cross-section pi (1/4 - d^2) between a and b, over its volume pi/6.
double slab_by_quadrature(double zc, double a, double b) {
  const int m = 200000;
  double s = 0;
  for (int q = 0; q < m; ++q) {
    const double z = a + (b - a) * (q + 0.5) / m, d = z - zc;
    if (std::abs(d) < 0.5) s += pi * (0.25 - d * d);
  }
  return s * (b - a) / m / (pi / 6.0);
}

continuum::GrainGrid grid() {
  continuum::GrainGrid g;
  g.nx = 4;
  g.ny = 3;
  g.nz = 40;
  g.dx = 2;
  g.dy = 2;
  g.dz = 0.25;
  return g;
}

}  // namespace

TEST(GrainState, SphereSlabFractionMatchesQuadrature) {
  // The closed form against quadrature (error of the midpoint rule with 2e5 points: < 1e-9 here), the whole
  // sphere, halves, and the partition of unity over planes of any thickness.
  EXPECT_DOUBLE_EQ(continuum::sphere_slab_fraction(1.0, 0.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(continuum::sphere_slab_fraction(1.0, 0.0, 1.0), 0.5);
  for (auto [zc, a, b] : {std::array{0.7, 0.5, 0.75}, std::array{0.7, 0.9, 1.3}, std::array{2.1, 1.55, 1.62}})
    EXPECT_NEAR(continuum::sphere_slab_fraction(zc, a, b), slab_by_quadrature(zc, a, b), 1e-9) << zc << " " << a;
  for (double dz : {0.125, 0.25, 0.3, 0.5, 1.0}) {
    double s = 0;
    for (int k = 0; k < 40; ++k) s += continuum::sphere_slab_fraction(3.1234, k * dz, (k + 1) * dz);
    EXPECT_NEAR(s, 1.0, 1e-14) << dz;
  }
}

TEST(GrainState, TheMassIsExactAndTheLayersCentreOfMassKept) {
  // 300 random grains (x, y anywhere, also outside the box: wrapped) between 0.5 and 6 sigma. Without the
  // vertical filter: each column's sum of n dV is its grains' lateral fractions, sum over grains of
  // f(x) f(y) (the floor's mass added; to rounding, 1e-12), the total 300; any split of the range gives the
  // same values as one call; the deposited centre of mass is the grains' mean height to O(dz^2) (cell
  // centres; bound dz^2 / 12 = 5e-3). With the default filter (0.35 sigma: 4 passes at dz = 0.25) the column
  // masses are the same to rounding and the centre of mass rises by what the reflection at the plate moves up
  // (grains within ~1 sigma of it): measured +0.0016 sigma here, bound 0.02.
  continuum::GrainGrid g = grid();
  g.smoothing = 0;
  const core::Philox rng(5, core::Stream::pattern_test);
  std::vector<continuum::Grain> grains(300);
  std::vector<double> expect(12, 0.0);
  double zmean = 0;
  for (std::size_t q = 0; q < grains.size(); ++q) {
    const auto r = rng.uniforms(q, 0);
    grains[q] = {24 * r[0] - 8, 18 * r[1] - 6, 0.5 + 5.5 * r[2], r[3] - 0.5, 0.1, -0.2};
    const double x = grains[q].x - 8 * std::floor(grains[q].x / 8), y = grains[q].y - 6 * std::floor(grains[q].y / 6);
    for (int j = -1; j <= 3; ++j)
      for (int i = -1; i <= 4; ++i)
        expect[std::size_t((i + 4) % 4 + 4 * ((j + 3) % 3))] +=
            continuum::sphere_slab_fraction(x, 2 * i, 2 * i + 2) * continuum::sphere_slab_fraction(y, 2 * j, 2 * j + 2);
    zmean += grains[q].z / 300.0;
  }
  const std::uint64_t cells = 12 * 40;
  auto moments = [&](const std::vector<double>& u, std::vector<double>& col) {
    col.assign(12, 0.0);
    double m = 0, mz = 0;
    for (std::uint64_t c = 0; c < cells; ++c) {
      const double dm = (u[c * continuum::ndof] - g.density_floor) * 2 * 2 * 0.25;
      col[c % 12] += dm;
      m += dm;
      mz += dm * ((double(c / 12) + 0.5) * 0.25);
    }
    return std::pair{m, mz / m};
  };
  const auto all = continuum::grain_state(grains, g, 0, cells);
  auto part1 = continuum::grain_state(grains, g, 0, 131);
  const auto part2 = continuum::grain_state(grains, g, 131, cells - 131);
  part1.insert(part1.end(), part2.begin(), part2.end());
  EXPECT_EQ(part1, all);
  std::vector<double> col;
  const auto [m, zc] = moments(all, col);
  EXPECT_NEAR(m, 300.0, 1e-11);
  for (int c = 0; c < 12; ++c) EXPECT_NEAR(col[c], expect[c], 1e-12) << "column " << c;
  EXPECT_NEAR(zc, zmean, 0.25 * 0.25 / 12);

  g.smoothing = 0.35;
  EXPECT_EQ(continuum::smoothing_passes(g.smoothing, g.dz), 4);
  std::vector<double> col_s;
  const auto [ms, zs] = moments(continuum::grain_state(grains, g, 0, cells), col_s);
  EXPECT_NEAR(ms, 300.0, 1e-11);
  for (int c = 0; c < 12; ++c) EXPECT_NEAR(col_s[c], col[c], 1e-12) << "column " << c;
  EXPECT_GT(zs, zc);
  EXPECT_LT(zs - zc, 0.02);
  // Away from the walls the filter keeps the first moment of the deposit (itself 5.1 to O(dz^2): 5.09925):
  // one grain at mid height, filtered and not, to rounding.
  const std::vector<continuum::Grain> one = {{1, 1, 5.1, 0, 0, 0}};
  std::vector<double> c1;
  const auto [m1, z1] = moments(continuum::grain_state(one, g, 0, cells), c1);
  g.smoothing = 0;
  const auto [m0, z0] = moments(continuum::grain_state(one, g, 0, cells), c1);
  EXPECT_NEAR(m1, 1.0, 1e-13);
  EXPECT_NEAR(z1, z0, 1e-12);
  EXPECT_NEAR(z0, 5.1, 0.25 * 0.25 / 12);
}

TEST(GrainState, MomentumAndEnergyAreTheGrainsAndTheTemperatureTheirVariance) {
  // Ten grains at one place (overlap does not matter here) with v = U + (+-a, 0, 0): every cell they reach
  // has u = U and T = a^2 / 3 (all ten weighted alike; to rounding); the totals of n u dV and E dV are the
  // grains' momentum and kinetic energy (the floor's atmosphere at rest at T_floor added), with and without
  // the vertical filter; a cell no grain reaches is the floor at rest at T_floor; a lone grain gives its
  // cells its velocity and the temperature floor.
  continuum::GrainGrid g = grid();
  const double a = 0.6, U[3] = {0.3, -0.1, 0.25};
  std::vector<continuum::Grain> grains;
  double p[3] = {0, 0, 0}, e = 0;
  for (int q = 0; q < 10; ++q) {
    const double s = q % 2 ? a : -a;
    grains.push_back({1.7, 0.9, 2.4, U[0] + s, U[1], U[2]});
    p[0] += U[0] + s;
    p[1] += U[1];
    p[2] += U[2];
    e += 0.5 * ((U[0] + s) * (U[0] + s) + U[1] * U[1] + U[2] * U[2]);
  }
  const double V = 2 * 2 * 0.25, cells = 12 * 40;
  for (double smoothing : {0.0, 0.35}) {
    g.smoothing = smoothing;
    const auto all = continuum::grain_state(grains, g, 0, 12 * 40);
    double P[3] = {0, 0, 0}, E = 0;
    int reached = 0;
    for (int c = 0; c < int(cells); ++c) {
      const double* u = &all[std::size_t(c) * continuum::ndof];
      for (int d = 0; d < 3; ++d) P[d] += u[1 + d] * V;
      E += u[4] * V;
      if (u[0] < 1e-6) {  // not reached: the floor at rest
        EXPECT_EQ(u[1], 0.0);
        EXPECT_NEAR(u[4] / u[0], 1.5 * g.temperature_floor, 1e-15);
        continue;
      }
      ++reached;
      const double n = u[0] - g.density_floor;  // the grains' share (the floor's is at rest)
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(u[1 + d] / n, U[d], 1e-12) << "cell " << c;
      const double kin = 0.5 * (U[0] * U[0] + U[1] * U[1] + U[2] * U[2]);
      EXPECT_NEAR((u[4] / n - kin) / 1.5, a * a / 3.0, 1e-9) << "cell " << c;
    }
    EXPECT_GE(reached, 4) << smoothing;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(P[d], p[d], 1e-12) << smoothing;
    EXPECT_NEAR(E, e + 1.5 * g.density_floor * g.temperature_floor * cells * V, 1e-12) << smoothing;
  }
  const std::vector<continuum::Grain> one = {{1, 1, 3, 0.2, 0, 0}};
  const auto lone = continuum::grain_state(one, g, 12 * 12, 1);  // column 0, z in [3, 3.25]: reached
  EXPECT_NEAR(lone[1] / lone[0], 0.2, 1e-8);
  EXPECT_NEAR((lone[4] / lone[0] - 0.5 * (lone[1] / lone[0]) * (lone[1] / lone[0])) / 1.5, g.temperature_floor, 1e-12);
}

TEST(GrainState, GrainsOutsideTheGridAreRefused) {
  const continuum::GrainGrid g = grid();  // height 10 sigma
  for (double z : {0.49, 9.6}) {
    const std::vector<continuum::Grain> bad = {{1, 1, z, 0, 0, 0}};
    EXPECT_THROW(continuum::grain_state(bad, g, 0, 10), core::Error) << z;
  }
  const std::vector<continuum::Grain> ok = {{1, 1, 0.5, 0, 0, 0}, {1, 1, 9.5, 0, 0, 0}};
  EXPECT_NO_THROW(continuum::grain_state(ok, g, 0, 10));
}

TEST(GrainState, DetachedMassGoesIntoTheLayersTopCell) {
  // -cont_initial_md_min_density: a layer of 288 random grains below 3.5 sigma (24 per column) and one lone
  // grain flying at 7.3 sigma. With the threshold each column's totals of n and n u are the same as
  // without it (to rounding, 1e-12: sums moved, not made), E too but for the temperature floor, no cell above a
  // column's layer top (its first cell below the threshold) holds more than the floor, and the lone grain's column held
  // mass near 7.3 sigma before (so that mass has come down into the layer); the same values on any split of the range.
  continuum::GrainGrid g = grid();
  const core::Philox rng(9, core::Stream::pattern_test);
  std::vector<continuum::Grain> grains;
  for (int q = 0; q < 288; ++q) {
    const auto r = rng.uniforms(std::uint64_t(q), 0);
    grains.push_back({8 * r[0], 6 * r[1], 0.5 + 3.0 * r[2], r[3] - 0.5, 0.2, -0.1});
  }
  grains.push_back({3.1, 2.9, 7.3, 0.4, -0.3, 1.5});
  const std::uint64_t cells = 12 * 40;
  const auto plain = continuum::grain_state(grains, g, 0, cells);
  g.min_density = 1e-3;
  const auto merged = continuum::grain_state(grains, g, 0, cells);
  auto part = continuum::grain_state(grains, g, 0, 200);
  const auto rest = continuum::grain_state(grains, g, 200, cells - 200);
  part.insert(part.end(), rest.begin(), rest.end());
  EXPECT_EQ(part, merged);
  const double V = 2 * 2 * 0.25;
  for (int c = 0; c < 12; ++c) {
    double a[continuum::ndof] = {0, 0, 0, 0, 0}, b[continuum::ndof] = {0, 0, 0, 0, 0};
    int top = 0;
    while (top < 40 && merged[(std::size_t(top) * 12 + c) * continuum::ndof] - g.density_floor >= g.min_density) ++top;
    ASSERT_GT(top, 4) << "column " << c << ": the layer reaches ~3 sigma";
    for (int k = 0; k < 40; ++k) {
      const double* p = &plain[(std::size_t(k) * 12 + c) * continuum::ndof];
      const double* m = &merged[(std::size_t(k) * 12 + c) * continuum::ndof];
      for (int d = 0; d < continuum::ndof; ++d) {
        a[d] += p[d] * V;
        b[d] += m[d] * V;
      }
      if (k >= top) {
        EXPECT_EQ(m[0], g.density_floor) << "column " << c << " plane " << k;
      }
    }
    for (int d = 0; d < 4; ++d) EXPECT_NEAR(b[d], a[d], 1e-12) << "column " << c << " value " << d;
    // E: the same but for the temperature floor's raise of cells one grain reaches (T = 0 there: + 1.5 n
    // T_floor per cell), which the lone grain's cells had and its merged top cell does not need.
    EXPECT_NEAR(b[4], a[4], 1.5 * g.temperature_floor * a[0]) << "column " << c;
  }
  // The lone grain's column (x in [2, 4], y in [2, 4]: column 1 + 4 = 5) held its blob near 7.3 sigma before.
  double above = 0;
  for (int k = 24; k < 36; ++k) above += (plain[(std::size_t(k) * 12 + 5) * continuum::ndof] - g.density_floor) * V;
  EXPECT_GT(above, 0.1);
}
