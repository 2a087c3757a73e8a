#pragma once
// Standard normal numbers from Philox words, three ways, selected by -sh_noise_generator (docs/sh.md,
// "Noise"):
//
// philox4x32_bm (default since 2026-12-24): core::Philox4x32 words through a Box-Muller transform in
//   single precision with own polynomials and no tables (box_muller_normals, end of this header): with
//   libm it was ~2.5x the ziggurat's cost per normal, vectorised without tables 0.78x (no gathers, no
//   rejections; docs/benchmarks.md "The gather-free transform").
// philox4x32: core::Philox4x32 (Philox4x32-10), one 32-bit word per normal and a
//   1024-layer ziggurat: 10 bits choose the layer, 1 bit the sign, 21 bits the uniform within the
//   layer (independent bits, so layer and value are not correlated). Layer widths are held in fixed
//   point (2^-28) so that a value is an exact integer product and one 64-bit table entry per layer
//   serves both the value and the rectangle test (gaussian.cpp says why and what it costs: a density
//   distortion <= 1.2e-8). Generated a block of consecutive counters at a time, by an AVX-512 kernel
//   (16 counters per vector), an AVX2 kernel (8) or a scalar one, chosen by a runtime CPU check; all do
//   the same integer operations and the same double operations in the same order, so they give the
//   same bits (tested).
// philox4x64 (the original): core::Philox (Philox4x64-10), one 64-bit word per normal and the ziggurat of
//   Marsaglia & Tsang (J. Stat. Softw. 5 (2000); 256 layers, double precision; 8 layer bits, 1 sign bit,
//   53 uniform bits).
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

// Box-Muller without tables (-sh_noise_generator philox4x32_bm): four standard normals for counter (a, b)
// of the Philox4x32 `rng`, pairs (r cos theta, r sin theta) from words (0, 1) and (2, 3), computed in single
// precision with own polynomials (gaussian.cpp: every kernel gives the same bits; |z| <= 5.77, largest
// error against an exact Box-Muller of the same words 9.2e-7). No rejection, no table: 2.8 against the
// ziggurat's 3.6 ns per counter in the AVX-512 kernel (docs/benchmarks.md).
std::array<double, 4> box_muller_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b);
// out[4 j + k] = box_muller_normals(rng, a, b0 + j)[k] for j < count, bit for bit; b0 + count <= 2^52.
void box_muller_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out,
                        Isa isa);
inline void box_muller_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count,
                               double* out) {
  box_muller_normals(rng, a, b0, count, out, best_isa());
}

}  // namespace sh
