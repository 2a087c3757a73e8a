#pragma once
// Sums of doubles that do not depend on the order of the terms, hence not on the number of ranks: each
// term is converted to a fixed-point integer (a multiple of 2^-80, truncated toward zero: exact for
// every term of magnitude above 2^-27, within 2^-80 of it below) and the integers are added exactly in
// 128 bits. For diagnostics over a grid (the continuum's mass, momentum and energy): the total is the
// same bits on 1 and 2 ranks, where a plain MPI_Allreduce of partial double sums differs at 1e-14.
// Range: the sum of the terms' magnitudes must stay below 2^46 (checked, so the integers cannot
// overflow). No MPI here (kernels use the class); the reduction over ranks: core/exact_reduce.hpp.

namespace core {

class ExactSum {
 public:
  static constexpr int fraction_bits = 80;
  void add(double x) {
    m_magnitude += x < 0 ? -x : x;  // NaN stays NaN and fails the range check
    if (m_magnitude < 0x1p46) m_sum += static_cast<__int128>(__builtin_ldexp(x, fraction_bits));
  }
  // The raw integer and the magnitude bound (for reductions).
  __int128 raw() const { return m_sum; }
  double magnitude() const { return m_magnitude; }
  void add_raw(__int128 r, double magnitude) {
    m_sum += r;
    m_magnitude += magnitude;
  }
  ExactSum& operator+=(const ExactSum& o) {
    add_raw(o.m_sum, o.m_magnitude);
    return *this;
  }
  // The sum, correctly rounded to double; a range overflow (or a non-finite term) throws core::Error.
  double value() const;

 private:
  __int128 m_sum = 0;
  double m_magnitude = 0;
};

}  // namespace core
