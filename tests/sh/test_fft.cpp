// The slab-decomposed FFT against a direct O(N^2) DFT, round trips, and rank-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "sh/slab_fft.hpp"
#include "support/mpi_test.hpp"

namespace {

using sh::Complex;

double field_value(int i, int j, int nx) {
  core::Philox rng(7, core::Stream::pattern_test);
  const std::uint64_t g = std::uint64_t(j) * nx + i;
  return rng.normals(99, g / 4)[g % 4];
}

void fill(sh::SlabFft& fft) {
  for (int jl = 0; jl < fft.rows(); ++jl)
    for (int i = 0; i < fft.nx(); ++i)
      fft.real()[jl * fft.real_stride() + i] = field_value(i, fft.row_start() + jl, fft.nx());
}

// Gathers the transposed spectrum into [m][n] global order on every rank.
std::vector<Complex> gather_spectrum(const sh::SlabFft& fft, const Complex* spec) {
  std::vector<double> mine;
  for (int ml = 0; ml < fft.cols(); ++ml)
    for (int n = 0; n < fft.ny(); ++n) {
      mine.push_back(spec[ml * fft.spec_stride() + n].real());
      mine.push_back(spec[ml * fft.spec_stride() + n].imag());
    }
  int size = testsupport::size(fft.comm());
  std::vector<int> counts(size), displs(size);
  int c = int(mine.size());
  MPI_Allgather(&c, 1, MPI_INT, counts.data(), 1, MPI_INT, fft.comm());
  int tot = 0;
  for (int r = 0; r < size; ++r) displs[r] = tot, tot += counts[r];
  std::vector<double> all(tot);
  MPI_Allgatherv(mine.data(), c, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, fft.comm());
  std::vector<Complex> out(all.size() / 2);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = Complex(all[2 * k], all[2 * k + 1]);
  return out;
}

}  // namespace

TEST(SlabFft, BlocksCoverEverything) {
  for (int n : {1, 5, 22, 513})
    for (int p : {1, 2, 3, 7}) {
      int next = 0;
      for (int r = 0; r < p; ++r) {
        const auto b = sh::block_of(n, p, r);
        EXPECT_EQ(b.start, next);
        next += b.count;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(SlabFft, MatchesDirectDft) {
  // A non-square grid with nx != ny catches swapped axes and wrong strides.
  const int nx = 10, ny = 6;
  sh::SlabFft fft(MPI_COMM_WORLD, nx, ny);
  fill(fft);
  auto spec = fft.make_spectrum();
  fft.forward(spec.data());
  const auto all = gather_spectrum(fft, spec.data());
  ASSERT_EQ(all.size(), std::size_t(fft.nxh()) * ny);
  double worst = 0;
  for (int m = 0; m < fft.nxh(); ++m)
    for (int n = 0; n < ny; ++n) {
      std::complex<long double> s = 0;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const long double ph =
              -2.0L * 3.14159265358979323846264338327950288L * ((long double)(m)*i / nx + (long double)(n)*j / ny);
          s += (long double)field_value(i, j, nx) * std::complex<long double>(std::cos(ph), std::sin(ph));
        }
      worst = std::max(worst, double(std::abs(std::complex<long double>(all[m * ny + n]) - s)));
    }
  // Values are O(1) Gaussians, |psi_hat| ~ sqrt(60); FFTW's rounding is a few ulp of that.
  EXPECT_LT(worst, 1e-12);
}

TEST(SlabFft, RoundTripIsNxNyTimesIdentity) {
  const int nx = 16, ny = 12;
  sh::SlabFft fft(MPI_COMM_WORLD, nx, ny);
  fill(fft);
  auto spec = fft.make_spectrum();
  fft.forward(spec.data());
  fft.backward(spec.data());
  double worst = 0;
  for (int jl = 0; jl < fft.rows(); ++jl)
    for (int i = 0; i < nx; ++i)
      worst = std::max(worst, std::fabs(fft.real()[jl * fft.real_stride() + i] / (nx * ny) -
                                        field_value(i, fft.row_start() + jl, nx)));
  EXPECT_LT(worst, 1e-14);
}

TEST(SlabFft, FusedRoundTripEqualsBackwardRowOpForward) {
  // round_trip(in, out, op) = backward(in), op on every real row, forward(out), bit for bit (the op
  // here a nonlinear map coupling neighbours, so that a row applied twice or skipped would show), with
  // in and out distinct and the same array; on however many ranks the test runs (1 and 2 in the
  // suite); 42^2 takes the three passes, 512 x 256 (1 MiB of rows, 512 KiB per rank on 2) the row-by-row path.
  for (const auto& [nx, ny] : {std::pair{42, 42}, std::pair{512, 256}}) {
    struct Ctx {
      int calls = 0;
    };
    auto op = [](void* ctx, double* row, int n) {
      auto& c = *static_cast<Ctx*>(ctx);
      for (int i = 0; i < n; ++i) row[i] = -row[i] * row[i] * row[i] * 1e-6 + 0.25 * row[(i + 1) % n];
      ++c.calls;
    };
    sh::SlabFft fft(MPI_COMM_WORLD, nx, ny);
    fill(fft);
    auto in = fft.make_spectrum();
    fft.forward(in.data());
    // Reference: the separate passes.
    auto ref = fft.make_spectrum();
    fft.backward(in.data());
    Ctx c0;
    for (int jl = 0; jl < fft.rows(); ++jl) op(&c0, fft.real() + jl * fft.real_stride(), nx);
    fft.forward(ref.data());
    const std::size_t n = fft.spec_size();
    auto out = fft.make_spectrum();
    Ctx c1;
    fft.round_trip(in.data(), out.data(), op, &c1);
    EXPECT_EQ(c1.calls, fft.rows());
    EXPECT_EQ(std::memcmp(out.data(), ref.data(), sizeof(Complex) * n), 0);
    fft.round_trip(in.data(), in.data(), op, &c1);  // in place
    EXPECT_EQ(std::memcmp(in.data(), ref.data(), sizeof(Complex) * n), 0);
    double norm = 0;
    for (std::size_t i = 0; i < n; ++i) norm += std::norm(ref[i]);
    EXPECT_GT(norm, 0.0);
  }
}

TEST(SlabFft, OneRankEqualsAllRanksBitForBit) {
  // The spectrum computed on the world communicator and on rank 0 alone must agree in every bit.
  const int nx = 42, ny = 42;
  sh::SlabFft world(MPI_COMM_WORLD, nx, ny);
  fill(world);
  auto spec = world.make_spectrum();
  world.forward(spec.data());
  const auto all = gather_spectrum(world, spec.data());
  world.backward(spec.data());
  const auto field = world.gather_real(0);
  MPI_Comm self;
  MPI_Comm_split(MPI_COMM_WORLD, testsupport::rank(), 0, &self);
  bool same = true;
  if (testsupport::rank() == 0) {
    sh::SlabFft one(self, nx, ny);
    fill(one);
    auto s1 = one.make_spectrum();
    one.forward(s1.data());
    const auto a1 = gather_spectrum(one, s1.data());
    one.backward(s1.data());
    const auto f1 = one.gather_real(0);
    same = a1.size() == all.size() && std::memcmp(a1.data(), all.data(), sizeof(Complex) * all.size()) == 0 &&
           f1.size() == field.size() && std::memcmp(f1.data(), field.data(), sizeof(double) * f1.size()) == 0;
  }
  MPI_Comm_free(&self);
  EXPECT_TRUE(testsupport::all_ranks(same));
}
