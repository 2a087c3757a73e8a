// 1 rank = 2 ranks, bit for bit, for the whole solver (noise of all three generators, every scheme,
// de-aliasing).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "sh/solver.hpp"
#include "sh_test_util.hpp"
#include "support/mpi_test.hpp"

namespace {

std::vector<double> run(MPI_Comm comm, const sh::SolverSettings& set, int steps) {
  sh::Solver s(comm, set);
  s.set_random(0.1);
  s.run(steps);
  return s.gather_field(0);
}

}  // namespace

TEST(ShRanks, OneRankEqualsAllRanksBitForBit) {
  MPI_Comm self;
  MPI_Comm_split(MPI_COMM_WORLD, testsupport::rank(), 0, &self);
  struct Case {
    sh::Scheme scheme;
    bool dealias;
    sh::Grid grid;
    sh::NoiseGenerator gen = sh::NoiseGenerator::philox4x32;
    bool fused = false;  // the ranks' run with the update fused into the forward transform (1 rank: not)
  };
  const Case cases[] = {{sh::Scheme::etd1, false, shtest::two_wavelengths()},
                        {sh::Scheme::etd2, false, shtest::two_wavelengths()},
                        {sh::Scheme::semi_implicit, false, shtest::two_wavelengths()},
                        {sh::Scheme::etd1, true, shtest::two_wavelengths()},
                        // uneven blocks: 13 kx columns and 18 rows on 2 ranks
                        {sh::Scheme::etd1, false, shtest::grid(24, 18, 8.0, 6.0)},
                        // the original generator (-sh_noise_generator philox4x64)
                        {sh::Scheme::etd1, false, shtest::two_wavelengths(), sh::NoiseGenerator::philox4x64},
                        // the fused update (the default above 256 KiB of local spectrum) on the ranks'
                        // transpose path against the stored-N path on one rank
                        {sh::Scheme::etd1, false, shtest::grid(24, 18, 8.0, 6.0), sh::NoiseGenerator::philox4x32, true},
                        {sh::Scheme::etd2, false, shtest::two_wavelengths(), sh::NoiseGenerator::philox4x32, true},
                        // the table-free Box-Muller (-sh_noise_generator philox4x32_bm)
                        {sh::Scheme::etd1, false, shtest::grid(24, 18, 8.0, 6.0), sh::NoiseGenerator::philox4x32_bm}};
  for (const Case& c : cases) {
    auto set = shtest::settings(c.grid, 0.15, 1.2e-2, 0.5, c.scheme, 9);
    set.dealias = c.dealias;
    set.noise_generator = c.gen;
    set.fuse_bytes = c.fused ? 0 : SIZE_MAX;
    const auto all = run(MPI_COMM_WORLD, set, 80);
    bool same = true;
    if (testsupport::rank() == 0) {
      set.fuse_bytes = SIZE_MAX;
      const auto one = run(self, set, 80);
      same = one.size() == all.size() && std::memcmp(one.data(), all.data(), sizeof(double) * one.size()) == 0;
      double norm = 0;
      for (double v : one) norm += v * v;
      EXPECT_GT(norm, 0.0);
    }
    EXPECT_TRUE(testsupport::all_ranks(same)) << sh::scheme_name(c.scheme) << (c.dealias ? " dealiased" : "") << " "
                                              << sh::noise_generator_name(c.gen) << (c.fused ? " fused" : "");
  }
  MPI_Comm_free(&self);
}
