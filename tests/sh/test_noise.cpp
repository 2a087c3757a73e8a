// The noise: structure and statistics of the Fourier-space draws, and the stationary linear-regime
// variance against the discrete linear theory (physics.md §C.4, §C.6; validation.md §C6).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/error.hpp"
#include "pattern/pattern.hpp"
#include "sh/fit_runner.hpp"
#include "sh/gaussian.hpp"
#include "sh/noise.hpp"
#include "sh/parameters.hpp"
#include "sh/solver.hpp"
#include "sh_test_util.hpp"
#include "support/mpi_test.hpp"

using sh::Complex;
using sh::Scheme;

namespace {

// One column of noise from each generator (the three -sh_noise_generator choices).
struct ColumnSource {
  sh::NoiseGenerator gen;
  core::Philox rng64;
  core::Philox4x32 rng32;
  ColumnSource(sh::NoiseGenerator g, std::uint64_t seed)
      : gen(g), rng64(seed, core::Stream::sh_noise), rng32(seed, core::Stream::sh_noise) {}
  void operator()(std::uint64_t step, int nx, int ny, int m, Complex* xi) const {
    if (gen == sh::NoiseGenerator::philox4x64)
      sh::draw_column_noise(rng64, step, nx, ny, m, xi);
    else
      sh::draw_column_noise(rng32, step, nx, ny, m, xi, sh::best_isa(),
                            gen == sh::NoiseGenerator::philox4x32_bm ? sh::Normals::box_muller : sh::Normals::ziggurat);
  }
};

const sh::NoiseGenerator generators[] = {sh::NoiseGenerator::philox4x32, sh::NoiseGenerator::philox4x32_bm,
                                         sh::NoiseGenerator::philox4x64};

// Structure, variances and keying of the columns of an nx x ny grid from one generator.
void columns_have_the_structure_of_a_real_fields_dft(const ColumnSource& draw, int nx, int ny) {
  std::vector<Complex> xi(ny);
  double s_re = 0, s_im = 0, s_self = 0;
  int n_pairs = 0, n_self = 0;
  for (int step = 0; step < 2000; ++step)
    for (int m = 0; m <= nx / 2; ++m) {
      draw(step, nx, ny, m, xi.data());
      const bool herm = (m == 0 || 2 * m == nx);
      for (int n = 0; n < ny; ++n) {
        if (herm && (n == 0 || 2 * n == ny)) {
          ASSERT_EQ(xi[n].imag(), 0.0);
          s_self += xi[n].real() * xi[n].real();
          ++n_self;
          continue;
        }
        if (herm) {
          ASSERT_EQ(xi[n], std::conj(xi[ny - n]));
          if (n > ny / 2) continue;  // a conjugate is not an independent draw
        }
        s_re += xi[n].real() * xi[n].real();
        s_im += xi[n].imag() * xi[n].imag();
        ++n_pairs;
      }
    }
  // Unit variance per part (variance 2 for the real self-conjugate modes); 4 sigma of the estimator,
  // whose relative standard deviation is sqrt(2/n).
  EXPECT_NEAR(s_re / n_pairs, 1.0, 4 * std::sqrt(2.0 / n_pairs));
  EXPECT_NEAR(s_im / n_pairs, 1.0, 4 * std::sqrt(2.0 / n_pairs));
  EXPECT_NEAR(s_self / n_self / 2.0, 1.0, 4 * std::sqrt(2.0 / n_self));
  // Keyed, not sequential: the same (step, column) gives the same numbers, another step others.
  std::vector<Complex> a(ny), b(ny), c(ny);
  draw(17, nx, ny, 3, a.data());
  draw(18, nx, ny, 3, c.data());
  draw(17, nx, ny, 3, b.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace

TEST(ShNoise, ColumnsHaveTheStructureOfARealFieldsDft) {
  for (const auto gen : generators) {
    SCOPED_TRACE(sh::noise_generator_name(gen));
    // ny = 10 and 12: Hermitian columns with an odd and an even number of canonical modes.
    for (const int ny : {10, 12}) columns_have_the_structure_of_a_real_fields_dft(ColumnSource(gen, 5), 12, ny);
  }
}

TEST(ShNoise, FourierDrawsAreRealSpaceWhiteNoise) {
  // Scaling each mode by sd = sqrt(N s^2 / 2) must give, after the inverse DFT, white noise of
  // variance s^2 per point (the cell-average convention of physics.md §C.4) with no correlation
  // between neighbours. 4 sigma tolerances with n = 42^2 * 60 samples.
  const int nx = 42, ny = 42, steps = 60;
  const double s2 = 0.37;
  sh::SlabFft fft(MPI_COMM_WORLD, nx, ny);
  auto spec = fft.make_spectrum();
  std::vector<Complex> xi(ny);
  const double sd = std::sqrt(double(nx) * ny * s2 / 2);
  for (const auto gen : generators) {
    SCOPED_TRACE(sh::noise_generator_name(gen));
    const ColumnSource draw(gen, 11);
    double sum2 = 0, sumx = 0, sumy = 0, count = 0;
    for (int step = 0; step < steps; ++step) {
      for (int ml = 0; ml < fft.cols(); ++ml) {
        draw(step, nx, ny, fft.col_start() + ml, xi.data());
        for (int n = 0; n < ny; ++n) spec[ml * fft.spec_stride() + n] = sd * xi[n];
      }
      fft.backward(spec.data());
      const auto f = fft.gather_real(0);
      if (testsupport::rank() == 0)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) {
            const double v = f[j * nx + i] / (nx * ny);
            sum2 += v * v;
            sumx += v * f[j * nx + (i + 1) % nx] / (nx * ny);
            sumy += v * f[((j + 1) % ny) * nx + i] / (nx * ny);
            count += 1;
          }
    }
    if (testsupport::rank() == 0) {
      EXPECT_NEAR(sum2 / count / s2, 1.0, 4 * std::sqrt(2.0 / count));
      EXPECT_NEAR(sumx / count / s2, 0.0, 4 / std::sqrt(count));
      EXPECT_NEAR(sumy / count / s2, 0.0, 4 / std::sqrt(count));
    }
  }
}

namespace {

struct Theory {
  double psi2 = 0;   // stationary <(psi - <psi>)^2>
  double sigma = 0;  // standard deviation of the time average of `samples` consecutive steps
};

// Discrete linear theory for the grid's modes (k = 0 excluded, as the measured <psi^2> is of psi - <psi>).
// Each conjugate pair is one complex OU mode: X = |psi_hat|^2 has Var X = <X>^2 and autocorrelation
// rho^{2 lag}; a self-conjugate mode is real: Var X = 2 <X>^2. The variance of the mean of M samples is
// Var X (1 + r)/(1 - r)/M with r = rho^2 (long-run limit).
Theory linear_theory(const sh::Grid& g, double eps, double noise, double dt, Scheme scheme, long samples) {
  const double n_pts = double(g.points());
  const double noise_rate = 2 * noise * n_pts / (g.dx() * g.dy());
  Theory t;
  double var = 0;
  for (int m = 0; m < g.nx; ++m)  // the full plane; conjugates are paired below
    for (int n = 0; n < g.ny; ++n) {
      if (m == 0 && n == 0) continue;
      const int mm = sh::Grid::signed_index(m, g.nx), nn = sh::Grid::signed_index(n, g.ny);
      const double kx = 2 * core::pi * mm / g.lx, ky = 2 * core::pi * nn / g.ly;
      const double rate = sh::growth_rate(eps, kx * kx + ky * ky);
      const double x = noise_rate * sh::stationary_variance(scheme, rate, dt);
      t.psi2 += x / (n_pts * n_pts);
      const double r = std::pow(sh::step_correlation(scheme, rate, dt), 2);
      const bool self = (m == 0 || 2 * m == g.nx) && (n == 0 || 2 * n == g.ny);
      // A pair contributes 2X/N^2 and is visited twice; a self-conjugate mode contributes X/N^2.
      const double v = self ? 2 * x * x / std::pow(n_pts, 4) : 0.5 * 4 * x * x / std::pow(n_pts, 4);
      var += v * (1 + r) / (1 - r);
    }
  t.sigma = std::sqrt(var / double(samples));
  return t;
}

double measure(const sh::SolverSettings& set, double relax_time, long samples) {
  sh::Solver s(MPI_COMM_WORLD, set);
  s.run(std::int64_t(relax_time / set.dt));
  double sum = 0;
  for (long k = 0; k < samples; ++k) {
    s.step();
    sum += shtest::psi2_parseval(s);
  }
  return sum / double(samples);
}

}  // namespace

TEST(ShNoise, LinearRegimeMatchesTheDiscreteLinearTheory) {
  // eps = -0.2, F = 1e-6 (the Hartree correction 3<psi^2>/|eps| ~ 1e-5 is far below the statistical
  // error), the paper's 42^2 grid with two wavelengths. Started from psi = 0 and relaxed for 200 time
  // units (40 relaxation times of the slowest mode). Tolerance: 4 standard deviations of the time
  // average, computed from the linear theory itself (0.4 % at dt = 0.5, 0.9 % at dt = 0.05).
  const sh::Grid g = shtest::two_wavelengths();
  const double eps = -0.2, noise = 1e-6;
  struct Case {
    Scheme scheme;
    double dt;
    long samples;
  };
  const Case cases[] = {{Scheme::etd1, 0.5, 40000},
                        {Scheme::etd1, 0.05, 80000},
                        {Scheme::etd2, 0.5, 10000},
                        {Scheme::semi_implicit, 0.5, 40000}};
  for (const Case& c : cases) {
    const Theory own = linear_theory(g, eps, noise, c.dt, c.scheme, c.samples);
    const Theory exact = linear_theory(g, eps, noise, c.dt, Scheme::etd1, c.samples);
    const double got = measure(shtest::settings(g, eps, noise, c.dt, c.scheme, 21), 200, c.samples);
    if (testsupport::rank() == 0)
      std::printf(
          "%-13s dt = %-4g <psi^2>/F = %.5f  own theory %.5f (sigma %.5f)  exact-OU theory %.5f  -> "
          "%+.2f sigma from own, %+.2f %% from exact\n",
          sh::scheme_name(c.scheme).c_str(), c.dt, got / noise, own.psi2 / noise, own.sigma / noise, exact.psi2 / noise,
          (got - own.psi2) / own.sigma, 100 * (got / exact.psi2 - 1));
    EXPECT_NEAR(got, own.psi2, 4 * own.sigma) << sh::scheme_name(c.scheme) << " dt " << c.dt;
    if (c.scheme == Scheme::semi_implicit && c.dt == 0.5) {
      // The semi-implicit scheme is biased at the paper's dt (-15 % here); the test sees that bias.
      EXPECT_LT(got, exact.psi2 - 10 * exact.sigma);
    }
  }
}

namespace {

// Streaming checks of a standard normal sample: moments to 4 standard errors of their estimators, a
// chi^2 test of the histogram against the exact normal CDF on 48 bins over [-6, 6] plus the two outer
// tails (dof 49: pass below 49 + 6 sqrt(98)), and tail counts against their binomial standard errors.
class NormalSample {
 public:
  static constexpr int bins = 48;
  void add(double v) {
    s1 += v;
    s2 += v * v;
    const double v4 = v * v * v * v;
    s4 += v4;
    s6 += v4 * v * v;
    n += 1;
    const int b = v < -6 ? 0 : v >= 6 ? bins + 1 : 1 + int((v + 6) / 12 * bins);
    count[b] += 1;
    for (int t = 0; t < 3; ++t) {
      above[t] += v > tails[t];
      below[t] += v < -tails[t];
    }
  }
  void check(bool sixth_moment) const {
    EXPECT_NEAR(s1 / n, 0.0, 4 / std::sqrt(n));
    EXPECT_NEAR(s2 / n, 1.0, 4 * std::sqrt(2 / n));
    EXPECT_NEAR(s4 / n, 3.0, 4 * std::sqrt(96 / n));  // Var(z^4) = 105 - 9 = 96
    if (sixth_moment) {
      EXPECT_NEAR(s6 / n, 15.0, 4 * std::sqrt(10170 / n));  // Var(z^6) = 10395 - 225
    }
    auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    double chi2 = 0;
    for (int b = 0; b < bins + 2; ++b) {
      const double lo = b == 0 ? -INFINITY : -6 + 12.0 * (b - 1) / bins;
      const double hi = b == bins + 1 ? INFINITY : -6 + 12.0 * b / bins;
      const double expect = n * (cdf(hi) - cdf(lo));
      if (expect > 5) chi2 += (count[b] - expect) * (count[b] - expect) / expect;
    }
    EXPECT_LT(chi2, 49 + 6 * std::sqrt(98.0));
    // Each side of each tail (the ziggurat's base strip beyond r = 3.654 is sampled by its own branch).
    for (int t = 0; t < 3; ++t) {
      const double p = 0.5 * std::erfc(tails[t] / std::sqrt(2.0));
      const double tol = 4 * std::sqrt(n * p * (1 - p));
      if (n * p < 25) continue;  // too few expected counts for a normal approximation
      EXPECT_NEAR(above[t], n * p, tol) << "P(z > " << tails[t] << ")";
      EXPECT_NEAR(below[t], n * p, tol) << "P(z < -" << tails[t] << ")";
    }
  }
  double size() const { return n; }

 private:
  static constexpr double tails[3] = {3.6541528853610088, 4.0, 4.5};
  double s1 = 0, s2 = 0, s4 = 0, s6 = 0, n = 0;
  std::vector<double> count = std::vector<double>(bins + 2, 0.0);
  double above[3] = {0, 0, 0}, below[3] = {0, 0, 0};
};

}  // namespace

TEST(ShNoise, ZigguratNormalsAreStandardNormal) {
  // The philox4x64 generator, 4e6 draws.
  core::Philox rng(13, core::Stream::sh_noise);
  NormalSample sample;
  for (long c = 0; c < 1000000; ++c)
    for (double v : sh::ziggurat_normals(rng, 7, std::uint64_t(c))) sample.add(v);
  sample.check(false);
}

TEST(ShNoise, Philox4x32IsRandom123WithTheDocumentedKeyAndCounter) {
  // Random123's known-answer vectors for Philox4x32-10 (kat_vectors), reached through the documented
  // packing key = {seed bits 0-31, seed bits 32-52 | stream << 21}, counter = {b lo, b hi, a lo, a hi}.
  struct Kat {
    std::uint64_t seed, stream, a, b;
    std::array<std::uint32_t, 4> words;
  };
  const Kat kats[] = {{0, 0, 0, 0, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
                      {(std::uint64_t(1) << 53) - 1,
                       2047,
                       ~std::uint64_t(0),
                       ~std::uint64_t(0),
                       {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
                      {0x1f31d0a4093822,
                       0x299f31d0 >> 21,
                       0x0370734413198a2e,
                       0x85a308d3243f6a88,
                       {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}}};
  for (const Kat& k : kats) {
    const core::Philox4x32 rng(k.seed, static_cast<core::Stream>(k.stream));
    EXPECT_EQ(rng.bits(k.a, k.b), k.words) << "seed " << k.seed;
  }
  // Seed and stream both reach the key; the two counter halves are not interchangeable.
  const core::Philox4x32 a(7, core::Stream::sh_noise), b(8, core::Stream::sh_noise), c(7, core::Stream::sh_initial);
  EXPECT_NE(a.bits(3, 4), b.bits(3, 4));
  EXPECT_NE(a.bits(3, 4), c.bits(3, 4));
  EXPECT_NE(a.bits(3, 4), a.bits(4, 3));
  EXPECT_THROW(core::Philox4x32(std::uint64_t(1) << 53, core::Stream::sh_noise), core::Error);
}

// Every kernel this CPU runs (generic, AVX2, AVX-512) gives, for every counter of a block, exactly the
// normals of the one-counter scalar reference: block starts and lengths that are and are not
// multiples of the SIMD widths (8, 16), a block crossing 2^32 in the low counter word (handled by
// the generic path), a high counter word != 0, and 10^5 counters. Returns the number of values beyond
// |z| = 3.654 (the ziggurat's tail branch).
template <class Block, class One>
long kernels_equal_the_scalar_reference(const Block& block, const One& one) {
  const core::Philox4x32 rng(21, core::Stream::sh_noise);
  struct Range {
    std::uint64_t b0;
    std::size_t count;
  };
  const Range blocks[] = {{0, 1},
                          {3, 7},
                          {5, 8},
                          {17, 15},
                          {1000, 16},
                          {12345, 17},
                          {99, 40},
                          {0, 100000},
                          {(std::uint64_t(1) << 32) - 5, 12},
                          {(std::uint64_t(1) << 40) + 3, 33}};
  int tested = 0;
  long tail = 0;
  for (const sh::Isa isa : {sh::Isa::generic, sh::Isa::avx2, sh::Isa::avx512}) {
    if (!sh::isa_available(isa)) {
      std::printf("kernel %s: not available on this CPU, not tested\n", sh::isa_name(isa).c_str());
      continue;
    }
    ++tested;
    for (const Range& blk : blocks) {
      const std::uint64_t step = 77 + blk.count;
      std::vector<double> got(4 * blk.count), want(4 * blk.count);
      block(rng, step, blk.b0, blk.count, got.data(), isa);
      for (std::size_t j = 0; j < blk.count; ++j) {
        const auto z = one(rng, step, blk.b0 + j);
        for (int k = 0; k < 4; ++k) want[4 * j + k] = z[k];
      }
      for (double v : want) tail += std::fabs(v) > 3.6541528853610088;
      EXPECT_EQ(std::memcmp(got.data(), want.data(), sizeof(double) * want.size()), 0)
          << sh::isa_name(isa) << " b0 " << blk.b0 << " count " << blk.count;
    }
  }
  std::printf("%d kernels tested; solver uses %s\n", tested, sh::isa_name(sh::best_isa()).c_str());
  return tail;
}

TEST(ShNoise, BlockKernelsEqualTheScalarReferenceBitForBit) {
  // The ziggurat; thousands of words take the rejection path (also through the AVX-512 kernel's
  // deferred list, flushed every 8 iterations that have a failed word).
  const long tail = kernels_equal_the_scalar_reference(
      [](const core::Philox4x32& r, std::uint64_t a, std::uint64_t b0, std::size_t n, double* out, sh::Isa isa) {
        sh::ziggurat_normals(r, a, b0, n, out, isa);
      },
      [](const core::Philox4x32& r, std::uint64_t a, std::uint64_t b) { return sh::ziggurat_normals(r, a, b); });
  EXPECT_GT(tail, 10);  // the tail branch (and so the rejection path) was exercised
}

TEST(ShNoise, BoxMullerKernelsEqualTheScalarReferenceBitForBit) {
  // The table-free Box-Muller (philox4x32_bm): single-precision polynomials, FMA in every kernel.
  kernels_equal_the_scalar_reference(
      [](const core::Philox4x32& r, std::uint64_t a, std::uint64_t b0, std::size_t n, double* out, sh::Isa isa) {
        sh::box_muller_normals(r, a, b0, n, out, isa);
      },
      [](const core::Philox4x32& r, std::uint64_t a, std::uint64_t b) { return sh::box_muller_normals(r, a, b); });
}

TEST(ShNoise, BoxMullerIsBoxMullerOfItsWords) {
  // Against an independent double-precision Box-Muller of the same Philox words (libm log, sqrt, cos,
  // sin): z = sqrt(-2 ln U) (cos, sin)(2 pi V), U = (floor(w0 / 2^8) + 1) 2^-24, V = floor(w1 / 2^6) 2^-26
  // (the quadrant's two bits and the fraction's 24 are the top 26 bits of w1), likewise (w2, w3).
  // Tolerance 2e-6: single precision at |z| <= 5.8 rounds to 3.5e-7 per operation, a dozen of them
  // (measured 9.2e-7); a wrong coefficient, quadrant or sign is off by >= 1e-4.
  const core::Philox4x32 rng(3, core::Stream::sh_noise);
  double worst = 0, largest = 0;
  for (std::uint64_t b = 0; b < 400000; ++b) {
    const auto w = rng.bits(11, b);
    const auto z = sh::box_muller_normals(rng, 11, b);
    for (int p = 0; p < 2; ++p) {
      const double u = (double(w[2 * p] >> 8) + 1) * 0x1.0p-24, v = double(w[2 * p + 1] >> 6) * 0x1.0p-26;
      const double r = std::sqrt(-2 * std::log(u)), th = 2 * core::pi * v;
      worst = std::max({worst, std::fabs(z[2 * p] - r * std::cos(th)), std::fabs(z[2 * p + 1] - r * std::sin(th))});
      largest = std::max(largest, r);
    }
  }
  EXPECT_LT(worst, 2e-6);
  EXPECT_GT(largest, 5.0);   // the far tail was reached (P(r > 5) = 3.7e-6 per pair, 8e5 pairs)
  EXPECT_LT(largest, 5.78);  // sqrt(2 ln 2^24) = 5.768
}

TEST(ShNoise, ManyColumnsAtOnceEqualColumnByColumn) {
  // draw_columns_noise (one block for consecutive columns, as the solver draws) gives exactly the
  // columns of draw_column_noise, including the Hermitian kx = 0 and nx/2 columns, on every kernel.
  const core::Philox4x32 rng(4, core::Stream::sh_noise);
  struct Range {
    int nx, ny, m0, cols;
  };
  const Range ranges[] = {{42, 42, 0, 22}, {42, 42, 5, 3}, {12, 10, 0, 7}, {24, 18, 7, 6}, {8, 4, 0, 5}};
  for (const sh::Isa isa : {sh::Isa::generic, sh::Isa::avx2, sh::Isa::avx512}) {
    if (!sh::isa_available(isa)) continue;
    for (const Range& r : ranges) {
      std::vector<Complex> all(std::size_t(r.cols) * r.ny), one(r.ny);
      sh::draw_columns_noise(rng, 9, r.nx, r.ny, r.m0, r.cols, all.data(), isa);
      for (int c = 0; c < r.cols; ++c) {
        sh::draw_column_noise(rng, 9, r.nx, r.ny, r.m0 + c, one.data(), sh::Isa::generic);
        EXPECT_EQ(std::memcmp(one.data(), all.data() + std::size_t(c) * r.ny, sizeof(Complex) * r.ny), 0)
            << sh::isa_name(isa) << " " << r.nx << "x" << r.ny << " column " << r.m0 + c;
      }
    }
  }
}

TEST(ShNoise, SolverGivesTheSameBitsWithEveryKernel) {
  // The whole noisy step (noise kernel and update kernel) with each instruction set this CPU has:
  // every scheme, de-aliasing, all three generators, and spectral columns of n_y/2 + 1 = 22, 9 and 11 modes
  // (the vector kernels' tails of 2, 1 and 3 modes: the AVX2 pair and scalar tails, the AVX-512 masks).
  struct Case {
    sh::Scheme scheme;
    bool dealias;
    sh::NoiseGenerator gen;
    sh::Grid grid;
  };
  const Case cases[] = {{Scheme::etd1, false, sh::NoiseGenerator::philox4x32, shtest::two_wavelengths()},
                        {Scheme::etd2, false, sh::NoiseGenerator::philox4x32, shtest::two_wavelengths()},
                        {Scheme::semi_implicit, false, sh::NoiseGenerator::philox4x32, shtest::two_wavelengths()},
                        {Scheme::etd1, true, sh::NoiseGenerator::philox4x32, shtest::grid(24, 16, 8.0, 6.0)},
                        {Scheme::etd2, false, sh::NoiseGenerator::philox4x64, shtest::grid(24, 16, 8.0, 6.0)},
                        {Scheme::etd1, false, sh::NoiseGenerator::philox4x32, shtest::grid(14, 20, 5.0, 7.0)},
                        {Scheme::etd1, false, sh::NoiseGenerator::philox4x32_bm, shtest::grid(14, 20, 5.0, 7.0)},
                        {Scheme::etd2, true, sh::NoiseGenerator::philox4x32_bm, shtest::two_wavelengths()}};
  for (const Case& c : cases) {
    auto set = shtest::settings(c.grid, 0.15, 1.2e-2, 0.5, c.scheme, 9);
    set.dealias = c.dealias;
    set.noise_generator = c.gen;
    std::vector<Complex> ref;
    for (const sh::Isa isa : {sh::Isa::generic, sh::Isa::avx2, sh::Isa::avx512}) {
      if (!sh::isa_available(isa)) continue;
      set.isa = isa;
      sh::Solver s(MPI_COMM_WORLD, set);
      s.set_random(0.1);
      s.run(40);
      const std::size_t n = std::size_t(s.fft().cols()) * s.fft().spec_stride();
      std::vector<Complex> got(s.spectrum(), s.spectrum() + n);
      if (ref.empty()) {
        ref = got;
        double norm = 0;
        for (const Complex& z : got) norm += std::norm(z);
        EXPECT_GT(norm, 0.0);
      } else {
        EXPECT_EQ(std::memcmp(ref.data(), got.data(), sizeof(Complex) * n), 0)
            << sh::scheme_name(c.scheme) << " " << sh::noise_generator_name(c.gen) << " " << sh::isa_name(isa);
      }
    }
  }
  sh::SolverSettings bad = shtest::settings(shtest::two_wavelengths(), 0.1, 1e-2, 0.5, Scheme::etd1, 1);
  for (const sh::Isa isa : {sh::Isa::avx2, sh::Isa::avx512})
    if (!sh::isa_available(isa)) {
      bad.isa = isa;
      EXPECT_THROW(sh::Solver(MPI_COMM_WORLD, bad), core::Error);
    }
}

TEST(ShNoise, FusedUpdateGivesTheSameBits) {
  // The update fused into the forward transform (each column of N updated while in cache; the default
  // above 256 KiB of local spectrum) against N stored first: every scheme (etd2's stored N_prev across
  // steps, its etd1 first step), all three generators, an odd column count (the last block of 8 partial).
  struct Case {
    sh::Scheme scheme;
    sh::NoiseGenerator gen;
    sh::Grid grid;
  };
  const Case cases[] = {{Scheme::etd1, sh::NoiseGenerator::philox4x32, shtest::two_wavelengths()},
                        {Scheme::etd2, sh::NoiseGenerator::philox4x32, shtest::two_wavelengths()},
                        {Scheme::semi_implicit, sh::NoiseGenerator::philox4x32, shtest::grid(24, 16, 8.0, 6.0)},
                        {Scheme::etd2, sh::NoiseGenerator::philox4x64, shtest::grid(14, 20, 5.0, 7.0)},
                        {Scheme::etd1, sh::NoiseGenerator::philox4x32_bm, shtest::grid(14, 20, 5.0, 7.0)}};
  for (const Case& c : cases) {
    auto set = shtest::settings(c.grid, 0.15, 1.2e-2, 0.5, c.scheme, 9);
    set.noise_generator = c.gen;
    std::vector<Complex> got[2];
    for (int fused = 0; fused < 2; ++fused) {
      set.fuse_bytes = fused ? 0 : SIZE_MAX;
      sh::Solver s(MPI_COMM_WORLD, set);
      s.set_random(0.1);
      s.run(40);
      got[fused].assign(s.spectrum(), s.spectrum() + std::size_t(s.fft().cols()) * s.fft().spec_stride());
    }
    double norm = 0;
    for (const Complex& z : got[0]) norm += std::norm(z);
    EXPECT_GT(norm, 0.0);
    EXPECT_EQ(std::memcmp(got[0].data(), got[1].data(), sizeof(Complex) * got[0].size()), 0)
        << sh::scheme_name(c.scheme) << " " << sh::noise_generator_name(c.gen);
  }
}

// 10^7 draws through the block kernel the solver uses: moments up to the 6th, histogram, the tails
// beyond r, 4 and 4.5 on each side (expected 1.3e3, 317 and 34 counts each), and no correlation between
// the four normals of a counter or between the same normal of neighbouring counters (4 / sqrt(pairs)).
template <class Block>
void block_normals_are_standard_normal(const Block& draw) {
  const core::Philox4x32 rng(13, core::Stream::sh_noise);
  const std::size_t block = 4096, blocks = 611;  // 2.5e6 counters
  std::vector<double> z(4 * block);
  NormalSample sample;
  double within = 0, across = 0, pairs_within = 0, pairs_across = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    draw(rng, 7, b * block, block, z.data());
    for (std::size_t j = 0; j < block; ++j)
      for (int k = 0; k < 4; ++k) {
        const double v = z[4 * j + k];
        sample.add(v);
        if (k < 3) {
          within += v * z[4 * j + k + 1];
          pairs_within += 1;
        }
        if (j + 1 < block) {
          across += v * z[4 * (j + 1) + k];
          pairs_across += 1;
        }
      }
  }
  EXPECT_GE(sample.size(), 1e7);
  sample.check(true);
  EXPECT_NEAR(within / pairs_within, 0.0, 4 / std::sqrt(pairs_within));
  EXPECT_NEAR(across / pairs_across, 0.0, 4 / std::sqrt(pairs_across));
}

TEST(ShNoise, Philox4x32NormalsAreStandardNormal) {
  // The former default generator (philox4x32: 32 bits per normal, ziggurat).
  block_normals_are_standard_normal([](const core::Philox4x32& r, std::uint64_t a, std::uint64_t b0, std::size_t n,
                                       double* out) { sh::ziggurat_normals(r, a, b0, n, out); });
}

TEST(ShNoise, BoxMullerNormalsAreStandardNormal) {
  // philox4x32_bm, the default; its pairs share a radius, so the within-counter correlation test also checks that
  // cos and sin of a pair are uncorrelated (they are: E[r^2 cos sin] = 0).
  block_normals_are_standard_normal([](const core::Philox4x32& r, std::uint64_t a, std::uint64_t b0, std::size_t n,
                                       double* out) { sh::box_muller_normals(r, a, b0, n, out); });
}

TEST(ShNoise, ModeResolvedSpectrumAndTimeCorrelation) {
  // validation.md C6, mode by mode: in the linear regime (eps = -0.2, F = 1e-6, etd1, dt = 0.5) each mode
  // is an OU process with <|psi_hat|^2> = F N/(dx dy |L_k|) and lag-one correlation e^{L_k dt}. Checked
  // for the slowest modes (|L| < 0.3: the ring |k| ~ 1, where errors in the k-dependence would show most)
  // and the correlation for modes with 0.3 <= |L| <= 3. 4 sigma tolerances from the OU theory:
  // Var(mean |z|^2) = v^2 (1 + r)/(1 - r)/M with r = e^{2 L dt}; Var(correlation) <= (1 - rho^2)/M.
  const sh::Grid g = shtest::two_wavelengths();
  const double eps = -0.2, noise = 1e-6, dt = 0.5;
  sh::Solver s(MPI_COMM_WORLD, shtest::settings(g, eps, noise, dt, Scheme::etd1, 31));
  s.run(400);
  const auto& f = s.fft();
  const std::size_t n_local = std::size_t(f.cols()) * g.ny;
  std::vector<double> p2(n_local, 0.0), cre(n_local, 0.0);
  std::vector<Complex> prev(n_local);
  for (int ml = 0; ml < f.cols(); ++ml)
    for (int n = 0; n < g.ny; ++n) prev[ml * g.ny + n] = s.spectrum()[ml * f.spec_stride() + n];
  const long samples = 20000;
  for (long t = 0; t < samples; ++t) {
    s.step();
    for (int ml = 0; ml < f.cols(); ++ml)
      for (int n = 0; n < g.ny; ++n) {
        const std::size_t i = ml * g.ny + n;
        const Complex z = s.spectrum()[ml * f.spec_stride() + n];
        p2[i] += std::norm(prev[i]);
        cre[i] += (z * std::conj(prev[i])).real();
        prev[i] = z;
      }
  }
  const double noise_rate = 2 * noise * double(g.points()) / (g.dx() * g.dy());
  int ring = 0, corr = 0, bad = 0;
  for (int ml = 0; ml < f.cols(); ++ml)
    for (int n = 0; n < g.ny; ++n) {
      const int m = f.col_start() + ml;
      if (g.self_conjugate(m, n)) continue;
      const double rate = sh::growth_rate(eps, g.k2(m, n));
      const std::size_t i = ml * g.ny + n;
      const double v = noise_rate * sh::stationary_variance(Scheme::etd1, rate, dt);
      const double rho = std::exp(rate * dt), r = rho * rho;
      if (std::fabs(rate) < 0.3) {
        const double sigma = v * std::sqrt((1 + r) / (1 - r) / samples);
        if (std::fabs(p2[i] / samples - v) > 4 * sigma) ++bad;
        ++ring;
      } else if (std::fabs(rate) <= 3) {
        const double c = cre[i] / p2[i];
        if (std::fabs(c - rho) > 4 * std::sqrt((1 - r) / samples)) ++bad;
        ++corr;
      }
    }
  int counts[3] = {ring, corr, bad}, all[3];
  MPI_Allreduce(counts, all, 3, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_GE(all[0], 7);  // the 12 ring modes of the full plane, 7 of them stored
  EXPECT_GE(all[1], 10);
  EXPECT_EQ(all[2], 0);
}

TEST(ShNoise, BelowOnsetBetweenLinearTheoryAndHartree) {
  // validation.md C7: with noise, below onset the cubic term renormalises the growth rate, r = -eps +
  // 3 <psi^2>(r) (Hartree), so <psi^2> lies between the Hartree value (lower) and the linear theory
  // (upper), approaching Hartree as eps -> 0-. Both are computed here on the run's own grid (k != 0).
  // Paper settings (F = 1.2e-2, 42^2, two wavelengths, dt = 0.5, 8000 + 2000 steps), 3 seeds per eps;
  // tolerance 3 standard errors of the seed average.
  core::Config cfg;
  for (const auto* t : sh::tables())
    for (const auto& s : t->specs()) cfg.add(core::parse_value(s, s.default_value, false));
  const sh::RunSettings base = sh::RunSettings::from_config(cfg);
  const sh::Grid& g = base.solver.grid;
  const double noise = base.solver.noise;
  const std::vector<double> eps = {-0.1, -0.05};
  const sh::Curve c = sh::run_sweeps(MPI_COMM_WORLD, base, pattern::Options{}, {noise}, eps, 3)[0];
  auto grid_sum = [&](double r) {  // (F/(lx ly)) sum_{k != 0} 1/(r + (1 - k^2)^2)
    double s = 0;
    for (int m = 0; m < g.nx; ++m)
      for (int n = 0; n < g.ny; ++n) {
        if (m == 0 && n == 0) continue;
        const double kx = 2 * core::pi * sh::Grid::signed_index(m, g.nx) / g.lx;
        const double ky = 2 * core::pi * sh::Grid::signed_index(n, g.ny) / g.ly;
        const double q = 1 - kx * kx - ky * ky;
        s += 1 / (r + q * q);
      }
    return noise / (g.lx * g.ly) * s;
  };
  double near_linear = 0, near_hartree = 0;  // at the eps nearest onset
  for (std::size_t i = 0; i < eps.size(); ++i) {
    const double linear = grid_sum(-eps[i]);
    double r = -eps[i];
    for (int it = 0; it < 500; ++it) r = 0.5 * r + 0.5 * (-eps[i] + 3 * grid_sum(r));  // damped fixed point
    const double hartree = grid_sum(r);
    const double got = c.psi2[i], err = c.psi2_sem[i];
    if (testsupport::rank() == 0)
      std::printf("eps %+.2f: Hartree %.5f <= measured %.5f +- %.5f <= linear %.5f\n", eps[i], hartree, got, err,
                  linear);
    EXPECT_GT(got, hartree - 3 * err);
    EXPECT_LT(got, linear + 3 * err);
    near_linear = linear;
    near_hartree = hartree;
  }
  // Closer to Hartree than to the linear theory nearer onset.
  EXPECT_LT(c.psi2.back() - near_hartree, near_linear - c.psi2.back());
}
