#include "core/exact_sum.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/exact_reduce.hpp"

namespace core {

double ExactSum::value() const {
  if (!(m_magnitude < 0x1p46))
    throw Error("ExactSum: a term is not finite, or the terms' magnitudes add up beyond the fixed-point range 2^46");
  // __int128 -> double rounds to nearest; the scaling by a power of two is exact.
  return std::ldexp(static_cast<double>(m_sum), -fraction_bits);
}

std::vector<ExactSum> exact_allreduce_sums(MPI_Comm comm, std::span<const ExactSum> local) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const std::size_t n = local.size();
  struct Part {
    __int128 raw;
    double magnitude;
  };
  std::vector<Part> mine(n), all(n * std::size_t(size));
  for (std::size_t i = 0; i < n; ++i) mine[i] = {local[i].raw(), local[i].magnitude()};
  const int bytes = int(n * sizeof(Part));
  MPI_Allgather(mine.data(), bytes, MPI_BYTE, all.data(), bytes, MPI_BYTE, comm);
  std::vector<ExactSum> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int r = 0; r < size; ++r)
      out[i].add_raw(all[std::size_t(r) * n + i].raw, all[std::size_t(r) * n + i].magnitude);
  return out;
}

std::vector<double> exact_allreduce(MPI_Comm comm, std::span<const ExactSum> local) {
  const std::vector<ExactSum> sums = exact_allreduce_sums(comm, local);
  std::vector<double> out(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) out[i] = sums[i].value();
  return out;
}

}  // namespace core
