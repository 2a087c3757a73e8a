// Cost of the SH noise generators alone (docs/benchmarks.md, "sh"): ns per Philox call = 4 normals.
//   bench_sh_noise [counters per block (512 = one 1024^2 column)] [blocks (513)]
// Candidates, interleaved in each of 15 rounds (medians and minima): the philox4x32 block ziggurat and the
// philox4x32_bm block Box-Muller (the default) on every kernel this CPU runs (sh::ziggurat_normals,
// sh::box_muller_normals(rng, a, b0, count, out, isa)), the ziggurat one counter
// at a time (the scalar reference), and the original philox4x64 generator one counter at a time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "sh/gaussian.hpp"

int main(int argc, char** argv) {
  const std::size_t block = argc > 1 ? std::size_t(std::atol(argv[1])) : 512;
  const std::size_t blocks = argc > 2 ? std::size_t(std::atol(argv[2])) : 513;
  const core::Philox4x32 rng32(1, core::Stream::sh_noise);
  const core::Philox rng64(1, core::Stream::sh_noise);
  std::vector<double> out(4 * block);
  std::uint64_t step = 0;
  std::vector<std::string> names;
  std::vector<std::function<void()>> fs;
  for (const sh::Isa isa : {sh::Isa::avx512, sh::Isa::avx2, sh::Isa::generic}) {
    if (!sh::isa_available(isa)) continue;
    names.push_back("philox4x32 block " + sh::isa_name(isa));
    fs.push_back([&, isa] {
      for (std::size_t b = 0; b < blocks; ++b) sh::ziggurat_normals(rng32, step, b * block, block, out.data(), isa);
    });
    names.push_back("philox4x32_bm block " + sh::isa_name(isa));
    fs.push_back([&, isa] {
      for (std::size_t b = 0; b < blocks; ++b) sh::box_muller_normals(rng32, step, b * block, block, out.data(), isa);
    });
  }
  names.push_back("philox4x32 one counter");
  fs.push_back([&] {
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t j = 0; j < block; ++j) {
        const auto z = sh::ziggurat_normals(rng32, step, b * block + j);
        std::memcpy(&out[4 * j], z.data(), sizeof z);
      }
  });
  names.push_back("philox4x64 one counter");
  fs.push_back([&] {
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t j = 0; j < block; ++j) {
        const auto z = sh::ziggurat_normals(rng64, step, b * block + j);
        std::memcpy(&out[4 * j], z.data(), sizeof z);
      }
  });
  const int reps = 15;
  std::vector<std::vector<double>> t(fs.size());
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k < fs.size(); ++k) {
      ++step;
      const auto t0 = std::chrono::steady_clock::now();
      fs[k]();
      t[k].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  const double calls = double(block) * double(blocks);
  std::printf("%zu blocks of %zu counters (4 normals each); ns per counter: median, min of %d rounds\n", blocks, block,
              reps);
  for (std::size_t k = 0; k < fs.size(); ++k) {
    std::sort(t[k].begin(), t[k].end());
    std::printf("  %-28s %8.2f %8.2f\n", names[k].c_str(), t[k][reps / 2] / calls * 1e9, t[k][0] / calls * 1e9);
  }
  return 0;
}
