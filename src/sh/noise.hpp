#pragma once
// The stochastic forcing, drawn directly in Fourier space (docs/sh.md "Noise"; physics.md §C.4).
//
// Real-space white noise of variance s^2 per grid point has an unnormalised DFT whose modes are
// independent complex Gaussians of total variance N s^2 (N = nx ny), except that the kx = 0 and
// kx = nx/2 columns are Hermitian (xi(m, ny - n) = conj xi(m, n)) and their self-conjugate modes
// (n = 0, ny/2) are real. draw_column_noise() produces exactly that structure for one kx column,
// in units where each of the real and imaginary parts has variance 1 (a self-conjugate mode: a real
// Gaussian of variance 2). Every value is a pure function of (seed, step, global mode index): the mode
// (m, n) uses Philox counter (step, (m ny + n)/2), normals 2 (n % 2) and 2 (n % 2) + 1 (ziggurat,
// sh/gaussian.hpp; or Box-Muller pair 0 or 1 of that counter), and a conjugate mode the counter of its
// canonical partner (n <= ny/2). So the
// noise does not depend on the rank count, the rank that owns the column, or the order of the calls.
// The two overloads are the two word sources of -sh_noise_generator, the Normals argument its two
// transforms of the Philox4x32 words (same structure, different realisations). Pure functions, no MPI.
#include <cstdint>
#include <string>

#include "core/rng.hpp"
#include "sh/gaussian.hpp"
#include "sh/slab_fft.hpp"

namespace sh {

// philox4x32_bm (default since 2026-12-24): Philox4x32-10 words through the table-free single-precision
// Box-Muller of sh/gaussian.hpp; philox4x32: the same words through the block SIMD ziggurat (the default
// before; other realisation, same statistics);
// philox4x64: the original Philox4x64-10 generator (kept selectable for comparisons and for runs made
// with it).
enum class NoiseGenerator { philox4x32, philox4x32_bm, philox4x64 };
// How the Philox4x32 words become normals.
enum class Normals { ziggurat, box_muller };
NoiseGenerator parse_noise_generator(const std::string& name);  // throws core::Error naming the option
std::string noise_generator_name(NoiseGenerator g);

// xi[n], n = 0 .. ny - 1, for global kx column m of an nx x ny grid (nx, ny even).
void draw_column_noise(const core::Philox& rng, std::uint64_t step, int nx, int ny, int m, Complex* xi);
void draw_column_noise(const core::Philox4x32& rng, std::uint64_t step, int nx, int ny, int m, Complex* xi,
                       Isa isa = best_isa(), Normals normals = Normals::ziggurat);
// The same for the `cols` consecutive columns m0 .. m0 + cols - 1: column m0 + c in xi[c ny .. c ny + ny).
// Their counters are consecutive, so this is one block of the SIMD kernel (no per-column overhead).
void draw_columns_noise(const core::Philox4x32& rng, std::uint64_t step, int nx, int ny, int m0, int cols, Complex* xi,
                        Isa isa = best_isa(), Normals normals = Normals::ziggurat);

}  // namespace sh
