// core::ExactSum: sums that do not depend on the order of their terms (the continuum's totals on any
// rank count).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "core/exact_reduce.hpp"

namespace {
double sum_of(const std::vector<double>& v) {
  core::ExactSum s;
  for (double x : v) s.add(x);
  return s.value();
}
}  // namespace

// Terms over 26 decades, both signs: every order (and a split into two partial sums, as two ranks make
// it) gives the same bits; the value agrees with a long-double sum of the terms sorted by magnitude
// (64-bit mantissa: error ~1e-19 relative per term, 1e-15 leaves room for 10^4 terms), and the plain
// double sum in two orders differs (what the class is for).
TEST(ExactSum, OrderDoesNotChangeTheBits) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> mant(-1.0, 1.0), expo(-20.0, 6.0);
  std::vector<double> v(10000);
  for (double& x : v) x = mant(gen) * std::pow(10.0, expo(gen));
  const double a = sum_of(v);
  std::vector<double> w = v;
  std::reverse(w.begin(), w.end());
  EXPECT_EQ(sum_of(w), a);
  std::shuffle(w.begin(), w.end(), gen);
  EXPECT_EQ(sum_of(w), a);
  core::ExactSum p, q;  // two "ranks"
  for (std::size_t i = 0; i < w.size(); ++i) (i % 3 == 0 ? p : q).add(w[i]);
  p.add_raw(q.raw(), q.magnitude());
  EXPECT_EQ(p.value(), a);
  std::vector<double> s = v;
  std::sort(s.begin(), s.end(), [](double x, double y) { return std::fabs(x) < std::fabs(y); });
  long double ref = 0;
  for (double x : s) ref += x;
  EXPECT_LT(std::fabs(double(ref) - a), 1e-15 * std::fabs(a));
  double plain = 0, plain_rev = 0;
  for (double x : v) plain += x;
  for (double x : w) plain_rev += x;
  EXPECT_NE(plain, plain_rev) << "the plain sum happened to agree; pick another seed";
}

// Cancellation: 1 + 1e-16 - 1 is 1e-16 to within the fixed point's 2^-80 (a double sum gives 0); terms
// above 2^-27 are exact (0.1 + 0.2 - 0.3 exactly as the three doubles add in exact arithmetic:
// 2^-55, checked with exact fractions).
TEST(ExactSum, CancellationIsExactToTheFixedPoint) {
  EXPECT_LE(std::fabs(sum_of({1.0, 1e-16, -1.0}) - 1e-16), 0x1p-80);
  EXPECT_EQ(sum_of({0.1, 0.2, -0.3}), 0x1p-55);
  EXPECT_EQ(sum_of({}), 0.0);
}

// Out of range: a NaN or infinite term, or magnitudes beyond 2^46, are errors (not a silent overflow).
TEST(ExactSum, OutOfRangeIsAnError) {
  EXPECT_THROW(sum_of({1.0, std::nan("")}), core::Error);
  EXPECT_THROW(sum_of({INFINITY}), core::Error);
  EXPECT_THROW(sum_of({0x1p45, 0x1p45}), core::Error);
  EXPECT_EQ(sum_of({0x1p44, 0x1p44}), 0x1p45);
}

// The collective on one rank is the local sum.
TEST(ExactSum, AllreduceOnOneRank) {
  std::vector<core::ExactSum> loc(2);
  loc[0].add(1.5);
  loc[0].add(-0.25);
  loc[1].add(3.0);
  const auto g = core::exact_allreduce(MPI_COMM_SELF, loc);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0], 1.25);
  EXPECT_EQ(g[1], 3.0);
}
