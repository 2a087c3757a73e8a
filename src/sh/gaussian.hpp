#pragma once
// Standard normal numbers from Philox words by the ziggurat method (Marsaglia & Tsang, J. Stat.
// Softw. 5 (2000); 256 layers, double precision), about 5x cheaper than Box-Muller (one log, one sqrt
// and one sine/cosine per pair), which made the noise 60 % of an SH step at 1024^2 (docs/sh.md, "Noise").
// Two word sources, selected by -sh_noise_generator (docs/sh.md, "Noise"):
//
// philox4x32 (default): core::Philox4x32 (Philox4x32-10), one 32-bit word per normal and a
//   1024-layer ziggurat: 10 bits choose the layer, 1 bit the sign, 21 bits the uniform within the
//   layer (independent bits, so layer and value are not correlated). Layer widths are held in fixed
//   point (2^-28) so that a value is an exact integer product and one 64-bit table entry per layer
//   serves both the value and the rectangle test (gaussian.cpp says why and what it costs: a density
//   distortion <= 1.2e-8). Generated a block of consecutive counters at a time, by an AVX-512 kernel
//   (16 counters per vector), an AVX2 kernel (8) or a scalar one, chosen by a runtime CPU check; all do
//   the same integer operations and the same double operations in the same order, so they give the
//   same bits (tested).
// philox4x64 (the original): core::Philox (Philox4x64-10), one 64-bit word per normal (8 layer bits,
//   1 sign bit, 53 uniform bits).
//
// Rejections (1.5 % of the 64-bit words, 0.43 % of the 32-bit ones) take fresh words from the same key and counter (a,
// b + s 2^52) with a slot s depending on the normal k and the attempt, so every value is a pure function of (seed,
// stream, a, b) whatever the block boundaries. The tail beyond r = 3.654 is sampled exactly (Marsaglia 1964) from
// 53-bit uniforms in both variants, and the wedges with a 53-bit uniform. Pure functions, no state besides the constant
// tables.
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
