#pragma once
// core::ExactSum over the ranks of a communicator: every rank gets the same bits, on any rank count.
#include <mpi.h>

#include <span>
#include <vector>

#include "core/exact_sum.hpp"

namespace core {

// The sums of `local` over all ranks of comm (collective), as sums (for storing them exactly) or as
// their values.
std::vector<ExactSum> exact_allreduce_sums(MPI_Comm comm, std::span<const ExactSum> local);
std::vector<double> exact_allreduce(MPI_Comm comm, std::span<const ExactSum> local);

}  // namespace core
