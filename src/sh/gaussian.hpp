#pragma once
// Standard normal numbers from Philox words by the ziggurat method (Marsaglia & Tsang, J. Stat.
// Softw. 5 (2000); 256 layers, double precision), about 5x cheaper than Box-Muller (one log, one sqrt
// and one sine/cosine per pair), which made the noise 60 % of an SH step at 1024^2 (docs/sh.md, "Noise").
// Two word sources, selected by -sh_noise_generator (docs/sh.md, "Noise"):
//
// philox4x32 (default): core::Philox4x32 (Philox4x32-10), one 32-bit word per normal: 8 bits choose
//   the layer, 1 bit the sign, 23 bits the uniform within the layer (independent bits, so the layer
//   and the value are not correlated). Generated a block of consecutive counters at a time, with an
//   AVX2 kernel (8 counters per vector, gathers for the tables) where the CPU has it and a scalar one
//   otherwise; integer arithmetic and the same double operations in the same order give the same
//   bits on both paths (tested).
// philox4x64 (the original): core::Philox (Philox4x64-10), one 64-bit word per normal (8 layer bits,
//   1 sign bit, 53 uniform bits).
//
// Rejections (1.2 % of the words) take fresh words from the same key and counter (a, b + s 2^52) with
// a slot s depending on the normal k and the attempt, so every value is a pure function of
// (seed, stream, a, b) whatever the block boundaries. The tail beyond r = 3.654 is sampled exactly
// (Marsaglia 1964) from 53-bit uniforms in both variants, and the wedges with a 53-bit uniform.
// Pure functions, no state besides the constant tables.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/rng.hpp"

namespace sh {

// Four independent standard normals for counter (a, b) of the Philox4x64 `rng`; b < 2^52.
std::array<double, 4> ziggurat_normals(const core::Philox& rng, std::uint64_t a, std::uint64_t b);

// Instruction sets of the block kernel. `best_isa()` is the fastest one this CPU runs (runtime check).
enum class Isa { generic, avx2, avx512 };
bool isa_available(Isa isa);
Isa best_isa();
std::string isa_name(Isa isa);

// Four independent standard normals for counter (a, b) of the Philox4x32 `rng`; b < 2^52 (the
// reference: one counter, scalar).
std::array<double, 4> ziggurat_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b);

// out[4 j + k] = ziggurat_normals(rng, a, b0 + j)[k] for j < count, bit for bit; b0 + count <= 2^52.
void ziggurat_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out,
                      Isa isa);
inline void ziggurat_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count,
                             double* out) {
  ziggurat_normals(rng, a, b0, count, out, best_isa());
}

}  // namespace sh
