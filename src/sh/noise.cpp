#include "sh/noise.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sh {

NoiseGenerator parse_noise_generator(const std::string& name) {
  if (name == "philox4x32") return NoiseGenerator::philox4x32;
  if (name == "philox4x32_bm") return NoiseGenerator::philox4x32_bm;
  if (name == "philox4x64") return NoiseGenerator::philox4x64;
  throw core::Error("option -sh_noise_generator = '" + name + "': expected philox4x32, philox4x32_bm or philox4x64");
}

std::string noise_generator_name(NoiseGenerator g) {
  switch (g) {
    case NoiseGenerator::philox4x32:
      return "philox4x32";
    case NoiseGenerator::philox4x32_bm:
      return "philox4x32_bm";
    case NoiseGenerator::philox4x64:
      break;
  }
  return "philox4x64";
}

namespace {

// Normals of counters b0 .. b0 + count - 1 by the chosen transform.
void normals_block(const core::Philox4x32& rng, std::uint64_t step, std::uint64_t b0, std::size_t count, Complex* xi,
                   Isa isa, Normals normals) {
  double* out = reinterpret_cast<double*>(xi);
  if (normals == Normals::box_muller)
    box_muller_normals(rng, step, b0, count, out, isa);
  else
    ziggurat_normals(rng, step, b0, count, out, isa);
}

// The Hermitian columns: self-conjugate modes real with the full variance, the rest conjugates.
void make_hermitian(int ny, Complex* xi) {
  static const double root2 = std::sqrt(2.0);
  xi[0] = Complex(root2 * xi[0].real(), 0.0);
  xi[ny / 2] = Complex(root2 * xi[ny / 2].real(), 0.0);
  for (int n = ny / 2 + 1; n < ny; ++n) xi[n] = std::conj(xi[ny - n]);
}

}  // namespace

void draw_column_noise(const core::Philox& rng, std::uint64_t step, int nx, int ny, int m, Complex* xi) {
  const std::uint64_t base = std::uint64_t(m) * std::uint64_t(ny);  // even, since ny is even
  const bool hermitian = (m == 0 || 2 * m == nx);
  const int n_end = hermitian ? ny / 2 + 1 : ny;  // canonical modes of this column
  for (int n = 0; n < n_end; n += 2) {
    const auto z = ziggurat_normals(rng, step, (base + std::uint64_t(n)) / 2);
    xi[n] = Complex(z[0], z[1]);
    if (n + 1 < n_end) xi[n + 1] = Complex(z[2], z[3]);
  }
  if (hermitian) make_hermitian(ny, xi);
}

void draw_column_noise(const core::Philox4x32& rng, std::uint64_t step, int nx, int ny, int m, Complex* xi, Isa isa,
                       Normals normals) {
  const bool hermitian = (m == 0 || 2 * m == nx);
  const int n_end = hermitian ? ny / 2 + 1 : ny;  // canonical modes of this column
  // Counters b0 .. b0 + count - 1 give the modes 0 .. 2 count - 1 in order, as (re, im) pairs of
  // doubles (std::complex<double> is two doubles, real part first). 2 count <= ny for ny >= 2, so a
  // Hermitian column's spare normals land in xi too and are overwritten by make_hermitian.
  const std::uint64_t b0 = std::uint64_t(m) * std::uint64_t(ny) / 2;
  const std::size_t count = std::size_t(n_end + 1) / 2;
  normals_block(rng, step, b0, count, xi, isa, normals);
  if (hermitian) make_hermitian(ny, xi);
}

void draw_columns_noise(const core::Philox4x32& rng, std::uint64_t step, int nx, int ny, int m0, int cols, Complex* xi,
                        Isa isa, Normals normals) {
  // Counter m ny/2 + j gives modes 2j, 2j + 1 of column m, so column m0 + c starts at xi + c ny. A
  // Hermitian column is drawn in full here; make_hermitian overwrites its n > ny/2 half, so the values
  // equal draw_column_noise's.
  const std::uint64_t b0 = std::uint64_t(m0) * std::uint64_t(ny) / 2;
  normals_block(rng, step, b0, std::size_t(cols) * std::size_t(ny / 2), xi, isa, normals);
  for (int c = 0; c < cols; ++c) {
    const int m = m0 + c;
    if (m == 0 || 2 * m == nx) make_hermitian(ny, xi + std::size_t(c) * std::size_t(ny));
  }
}

}  // namespace sh
