#include "sh/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/error.hpp"
#include "sh/noise.hpp"
#include "sh/ordered_sum.hpp"

namespace sh {

Solver::Solver(MPI_Comm comm, const SolverSettings& s)
    : m_set(s),
      m_fft(comm, s.grid.nx, s.grid.ny),
      m_noise_rng(s.seed, core::Stream::sh_noise),
      m_init_rng(s.seed, core::Stream::sh_initial),
      m_noise_rng32(s.seed, core::Stream::sh_noise) {
  if (!(s.dt > 0)) throw core::Error("SH time step must be positive");
  if (!(s.noise >= 0)) throw core::Error("SH noise strength F must be >= 0");
  if (!isa_available(s.isa)) throw core::Error("SH kernels: this CPU has no " + isa_name(s.isa));
  const Grid& g = m_set.grid;
  m_psi = m_fft.make_spectrum();
  m_nl = m_fft.make_spectrum();
  m_nl_prev = m_fft.make_spectrum();
  const std::size_t size = m_fft.spec_size();
  m_rate = AlignedBuffer<double>(size);
  m_e = AlignedBuffer<double>(size);
  m_q = AlignedBuffer<double>(size);
  m_qp = AlignedBuffer<double>(size);
  m_sd = AlignedBuffer<double>(size);
  const std::size_t chunk = std::max<std::size_t>(1, 2048 / std::size_t(g.ny));  // columns per noise draw
  m_xi.assign(chunk * std::size_t(g.ny), Complex(0, 0));
  m_noisy = s.noise > 0;
  // Noise variance per unit time of one mode of the unnormalised DFT (physics.md §C.4).
  const double noise_rate = 2.0 * s.noise * double(g.points()) / (g.dx() * g.dy());
  const std::size_t stride = m_fft.spec_stride();
  for (int ml = 0; ml < m_fft.cols(); ++ml) {
    const int m = m_fft.col_start() + ml;
    for (int n = 0; n < g.ny; ++n) {
      const std::size_t i = std::size_t(ml) * stride + n;
      const double rate = growth_rate(s.eps, g.k2(m, n));
      const ModeCoefficients c = mode_coefficients(s.scheme, rate, s.dt, noise_rate);
      m_rate[i] = rate;
      m_e[i] = c.e;
      m_q[i] = c.q;
      m_qp[i] = c.q_prev;
      m_sd[i] = c.sd;
      // 2/3 rule: modes beyond two thirds of the largest resolved wavenumber are removed entirely.
      if (s.dealias && (3 * m > g.nx || 3 * std::abs(Grid::signed_index(n, g.ny)) > g.ny)) {
        m_e[i] = m_q[i] = m_qp[i] = m_sd[i] = 0;
      }
    }
  }
}

void Solver::set_field(const std::function<double(int, int)>& psi) {
  const int nx = m_set.grid.nx;
  double* r = m_fft.real();
  for (int jl = 0; jl < m_fft.rows(); ++jl) {
    const int j = m_fft.row_start() + jl;
    for (int i = 0; i < nx; ++i) r[std::size_t(jl) * m_fft.real_stride() + i] = psi(i, j);
  }
  m_fft.forward(m_psi.data());
  m_step = 0;
  m_have_prev = false;
  m_nl_prev.zero();
}

void Solver::set_random(double amplitude) {
  const int nx = m_set.grid.nx;
  set_field([&](int i, int j) {
    const std::uint64_t g = std::uint64_t(j) * std::uint64_t(nx) + std::uint64_t(i);
    return amplitude * m_init_rng.normals(0, g / 4)[g % 4];
  });
}

void Solver::set_stripes(double amplitude, int mx, int my) {
  const Grid& g = m_set.grid;
  set_field([&](int i, int j) {
    return amplitude * std::cos(2.0 * core::pi * (double(mx) * i / g.nx + double(my) * j / g.ny));
  });
}

namespace {

// One row of the nonlinear term: r[i] <- -((p p) p), p = r[i] inv_n. Every kernel does the same IEEE
// operations per point (the sign flip as a sign-bit xor, as the scalar -x), so all give the same bits
// (tested with the update kernels). At 42^2 this loop was ~4% of a noisy step as 2-wide code, ~1.3%
// as 8-wide.
void cube_generic(double* r, int n0, int n, double inv_n) {
  for (int i = n0; i < n; ++i) {
    const double p = r[i] * inv_n;
    r[i] = -(p * p * p);
  }
}

#if defined(__x86_64__)
__attribute__((target("avx512f"), always_inline)) inline __m512d neg_cube8(__m512d x, __m512d s) {
  const __m512i sign = _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ull));
  const __m512d p = _mm512_mul_pd(x, s);
  return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(_mm512_mul_pd(_mm512_mul_pd(p, p), p)), sign));
}

__attribute__((target("avx512f"))) void cube_avx512(double* r, int n, double inv_n) {
  const __m512d s = _mm512_set1_pd(inv_n);
  int i = 0;
  for (; i + 8 <= n; i += 8) _mm512_storeu_pd(r + i, neg_cube8(_mm512_loadu_pd(r + i), s));
  if (i < n) {
    const __mmask8 k = static_cast<__mmask8>((1u << (n - i)) - 1);
    _mm512_mask_storeu_pd(r + i, k, neg_cube8(_mm512_maskz_loadu_pd(k, r + i), s));
  }
}

__attribute__((target("avx2"))) void cube_avx2(double* r, int n, double inv_n) {
  const __m256d s = _mm256_set1_pd(inv_n), sign = _mm256_set1_pd(-0.0);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d p = _mm256_mul_pd(_mm256_loadu_pd(r + i), s);
    _mm256_storeu_pd(r + i, _mm256_xor_pd(_mm256_mul_pd(_mm256_mul_pd(p, p), p), sign));
  }
  if (i + 2 <= n) {  // a pair left (nx = 42), in the vector unit as the update's last pair
    const __m128d p = _mm_mul_pd(_mm_loadu_pd(r + i), _mm256_castpd256_pd128(s));
    _mm_storeu_pd(r + i, _mm_xor_pd(_mm_mul_pd(_mm_mul_pd(p, p), p), _mm256_castpd256_pd128(sign)));
    i += 2;
  }
  cube_generic(r, i, n, inv_n);
}
#endif

void cube_row(Isa isa, double* r, int n, double inv_n) {
#if defined(__x86_64__)
  if (isa == Isa::avx512) return cube_avx512(r, n, inv_n);
  if (isa == Isa::avx2) return cube_avx2(r, n, inv_n);
#endif
  (void)isa;
  cube_generic(r, 0, n, inv_n);
}

}  // namespace

namespace {

// One column's update psi <- e psi + q N (+ q' N_prev) (+ sd xi); psi is read and written once.
// Prev and Noise are fixed per instantiation, so the loops have no branches. Every kernel does, per
// real and imaginary part, the same IEEE operations in the same order ((e psi + q N) + q' N_prev) +
// sd xi (no FMA: -ffp-contract=off), so all give the same bits (tested).
struct ColumnArgs {
  int ny;
  Complex* psi;
  const Complex *nl, *nlp, *xi;
  const double *e, *q, *qp, *sd;
};

// Always inlined, so that in the AVX2 kernel's tail it is VEX code too: as a separate function GCC 12
// reached it by a tail jump without vzeroupper, and its legacy-SSE instructions then ran with the upper
// halves of the ymm registers dirty, which cost as much as the other 40 modes of a 42-mode column
// (measured 2026-12-21: the same scalar tail compiled for AVX2 is as fast as the vector pair).
template <bool Prev, bool Noise>
[[gnu::always_inline]] inline void update_generic(const ColumnArgs& c, int n0) {
  for (int n = n0; n < c.ny; ++n) {
    double re = c.e[n] * c.psi[n].real() + c.q[n] * c.nl[n].real();
    double im = c.e[n] * c.psi[n].imag() + c.q[n] * c.nl[n].imag();
    if constexpr (Prev) {
      re += c.qp[n] * c.nlp[n].real();
      im += c.qp[n] * c.nlp[n].imag();
    }
    if constexpr (Noise) {
      re += c.sd[n] * c.xi[n].real();
      im += c.sd[n] * c.xi[n].imag();
    }
    c.psi[n] = Complex(re, im);
  }
}

#if defined(__x86_64__)
// GCC 12 warns falsely about the _mm512_undefined_*() placeholders inside its own AVX-512 intrinsics
// (GCC bug 105593); nothing here reads an uninitialised value.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// (x[n], x[n], x[n+1], x[n+1], ..., x[n+3], x[n+3]): coefficients onto their modes' (re, im).
__attribute__((target("avx512f"), always_inline)) inline __m512d coef8(const double* x, int n) {
  return _mm512_permutexvar_pd(_mm512_setr_epi64(0, 0, 1, 1, 2, 2, 3, 3),
                               _mm512_castpd256_pd512(_mm256_loadu_pd(x + n)));
}

// The same for the modes of mask kc only (a column's last 1-3 modes; the other lanes are zero).
__attribute__((target("avx512f"), always_inline)) inline __m512d coef8m(__mmask8 kc, const double* x, int n) {
  return _mm512_permutexvar_pd(_mm512_setr_epi64(0, 0, 1, 1, 2, 2, 3, 3), _mm512_maskz_loadu_pd(kc, x + n));
}

// 4 modes (8 doubles) per iteration, then the last 1-3 masked.
template <bool Prev, bool Noise>
__attribute__((target("avx512f"))) void update_avx512(const ColumnArgs& c) {
  auto coef = coef8;
  double* psi = reinterpret_cast<double*>(c.psi);
  const double* nl = reinterpret_cast<const double*>(c.nl);
  const double* nlp = reinterpret_cast<const double*>(c.nlp);
  const double* xi = reinterpret_cast<const double*>(c.xi);
  int n = 0;
  for (; n + 4 <= c.ny; n += 4) {
    __m512d r = _mm512_add_pd(_mm512_mul_pd(coef(c.e, n), _mm512_loadu_pd(psi + 2 * n)),
                              _mm512_mul_pd(coef(c.q, n), _mm512_loadu_pd(nl + 2 * n)));
    if constexpr (Prev) r = _mm512_add_pd(r, _mm512_mul_pd(coef(c.qp, n), _mm512_loadu_pd(nlp + 2 * n)));
    if constexpr (Noise) r = _mm512_add_pd(r, _mm512_mul_pd(coef(c.sd, n), _mm512_loadu_pd(xi + 2 * n)));
    _mm512_storeu_pd(psi + 2 * n, r);
  }
  if (n < c.ny) {  // the last 1-3 modes with masked loads and stores (lanes past the column unused)
    const __mmask8 k = static_cast<__mmask8>((1u << (2 * (c.ny - n))) - 1);
    const __mmask8 kc = static_cast<__mmask8>((1u << (c.ny - n)) - 1);
    __m512d r = _mm512_add_pd(_mm512_mul_pd(coef8m(kc, c.e, n), _mm512_maskz_loadu_pd(k, psi + 2 * n)),
                              _mm512_mul_pd(coef8m(kc, c.q, n), _mm512_maskz_loadu_pd(k, nl + 2 * n)));
    if constexpr (Prev) r = _mm512_add_pd(r, _mm512_mul_pd(coef8m(kc, c.qp, n), _mm512_maskz_loadu_pd(k, nlp + 2 * n)));
    if constexpr (Noise) r = _mm512_add_pd(r, _mm512_mul_pd(coef8m(kc, c.sd, n), _mm512_maskz_loadu_pd(k, xi + 2 * n)));
    _mm512_mask_storeu_pd(psi + 2 * n, k, r);
  }
}
#pragma GCC diagnostic pop

template <bool Prev, bool Noise>
__attribute__((target("avx2"), always_inline)) inline void update2_avx2(double* psi, const double* nl,
                                                                        const double* nlp, const double* xi, __m256d e,
                                                                        __m256d q, __m256d qp, __m256d sd) {
  __m256d r = _mm256_add_pd(_mm256_mul_pd(e, _mm256_loadu_pd(psi)), _mm256_mul_pd(q, _mm256_loadu_pd(nl)));
  if constexpr (Prev) r = _mm256_add_pd(r, _mm256_mul_pd(qp, _mm256_loadu_pd(nlp)));
  if constexpr (Noise) r = _mm256_add_pd(r, _mm256_mul_pd(sd, _mm256_loadu_pd(xi)));
  _mm256_storeu_pd(psi, r);
}

// (x[n], x[n], x[n+1], x[n+1]): the coefficients of modes n, n + 1 onto their (re, im).
__attribute__((target("avx2"), always_inline)) inline __m256d pair_coef(const double* x, int n) {
  const __m128d v = _mm_loadu_pd(x + n);
  return _mm256_set_m128d(_mm_unpackhi_pd(v, v), _mm_unpacklo_pd(v, v));
}

// 4 modes per iteration as two vectors of 2 modes, then a last pair (the scalar tail for the last 2 of
// 42 modes, reached as legacy-SSE code, cost as much as the other 40: 3.8 of 21.6 us per 42^2 step
// went to the update, 0.9 with the pair; see update_generic).
template <bool Prev, bool Noise>
__attribute__((target("avx2"))) void update_avx2(const ColumnArgs& c) {
  double* psi = reinterpret_cast<double*>(c.psi);
  const double* nl = reinterpret_cast<const double*>(c.nl);
  const double* nlp = reinterpret_cast<const double*>(c.nlp);
  const double* xi = reinterpret_cast<const double*>(c.xi);
  int n = 0;
  for (; n + 4 <= c.ny; n += 4) {
    const __m256d e = _mm256_loadu_pd(c.e + n), q = _mm256_loadu_pd(c.q + n);
    __m256d qp = _mm256_setzero_pd(), sd = _mm256_setzero_pd();
    if constexpr (Prev) qp = _mm256_loadu_pd(c.qp + n);
    if constexpr (Noise) sd = _mm256_loadu_pd(c.sd + n);
    // Modes n, n + 1 (coefficients (x0, x0, x1, x1)), then n + 2, n + 3 ((x2, x2, x3, x3)).
    update2_avx2<Prev, Noise>(psi + 2 * n, nl + 2 * n, nlp + 2 * n, xi + 2 * n, _mm256_permute4x64_pd(e, 0x50),
                              _mm256_permute4x64_pd(q, 0x50), _mm256_permute4x64_pd(qp, 0x50),
                              _mm256_permute4x64_pd(sd, 0x50));
    update2_avx2<Prev, Noise>(psi + 2 * n + 4, nl + 2 * n + 4, nlp + 2 * n + 4, xi + 2 * n + 4,
                              _mm256_permute4x64_pd(e, 0xfa), _mm256_permute4x64_pd(q, 0xfa),
                              _mm256_permute4x64_pd(qp, 0xfa), _mm256_permute4x64_pd(sd, 0xfa));
  }
  if (n + 2 <= c.ny) {  // the last two modes (ny = 42: 2 of every 42) as one more vector
    update2_avx2<Prev, Noise>(psi + 2 * n, nl + 2 * n, nlp + 2 * n, xi + 2 * n, pair_coef(c.e, n), pair_coef(c.q, n),
                              Prev ? pair_coef(c.qp, n) : _mm256_setzero_pd(),
                              Noise ? pair_coef(c.sd, n) : _mm256_setzero_pd());
    n += 2;
  }
  update_generic<Prev, Noise>(c, n);
}
#endif

template <bool Prev, bool Noise>
void update_column(Isa isa, const ColumnArgs& c) {
#if defined(__x86_64__)
  if (isa == Isa::avx512) return update_avx512<Prev, Noise>(c);
  if (isa == Isa::avx2) return update_avx2<Prev, Noise>(c);
#endif
  (void)isa;
  update_generic<Prev, Noise>(c, 0);
}

}  // namespace

void Solver::step() {
  const bool etd2 = m_set.scheme == Scheme::etd2;
  // etd2 has no N^{n-1} on its first step: that step is etd1 (q = dt phi1(L dt)).
  std::vector<double> q_first;
  if (etd2 && !m_have_prev) q_first.resize(std::size_t(m_set.grid.ny));
  StepState st{this, etd2, etd2 && m_have_prev, q_first.empty() ? nullptr : q_first.data()};
  // N = DFT(-psi^3): the cube on each real row inside SlabFft::round_trip. When the local spectrum does
  // not fit in cache (fuse_bytes, 256 KiB as the row pass), each column of N goes straight into that column's
  // update while it is in cache (round_trip with a column op), so N never goes through memory except
  // for etd2's next step: 1024^2 on 1 rank 7% faster; at 42^2 the whole step is in cache and storing N
  // then updating is 1% faster (2026-12-24, docs/benchmarks.md). The same operations either way, so the
  // same bits.
  struct Cube {
    Isa isa;
    double inv_n;
  } cube{m_set.isa, 1.0 / double(m_set.grid.points())};
  const SlabFft::RowOp cube_op = [](void* ctx, double* row, int nx) {
    const Cube& c = *static_cast<const Cube*>(ctx);
    cube_row(c.isa, row, nx, c.inv_n);
  };
  if (m_fft.spec_size() * sizeof(Complex) > m_set.fuse_bytes) {
    m_fft.round_trip(
        m_psi.data(), cube_op, &cube,
        [](void* ctx, int ml, const Complex* nl) {
          const auto& s = *static_cast<const StepState*>(ctx);
          s.solver->update(s, ml, nl);
        },
        &st);
  } else {
    m_fft.round_trip(m_psi.data(), m_nl.data(), cube_op, &cube);
    for (int ml = 0; ml < m_fft.cols(); ++ml) update(st, ml, m_nl.data() + std::size_t(ml) * m_fft.spec_stride());
  }
  if (etd2) {
    std::swap(m_nl, m_nl_prev);
    m_have_prev = true;
  }
  ++m_step;
}

void Solver::update(const StepState& st, int ml, const Complex* nl) {
  const std::size_t stride = m_fft.spec_stride();
  const int nx = m_set.grid.nx, ny = m_set.grid.ny;
  const Isa isa = m_set.isa;
  // The noise is drawn for a chunk of columns at a time (m_xi, at most ~32 KB, so it stays in cache
  // until the updates read it).
  const int chunk = int(m_xi.size()) / ny;
  const int m = m_fft.col_start() + ml;
  const Complex* xi = m_xi.data() + std::size_t(ml % chunk) * std::size_t(ny);
  if (m_noisy && ml % chunk == 0) {
    const int cols = std::min(chunk, m_fft.cols() - ml);
    if (m_set.noise_generator != NoiseGenerator::philox4x64)
      draw_columns_noise(
          m_noise_rng32, std::uint64_t(m_step), nx, ny, m, cols, m_xi.data(), isa,
          m_set.noise_generator == NoiseGenerator::philox4x32_bm ? Normals::box_muller : Normals::ziggurat);
    else
      for (int c = 0; c < cols; ++c)
        draw_column_noise(m_noise_rng, std::uint64_t(m_step), nx, ny, m + c, m_xi.data() + std::size_t(c) * ny);
  }
  const std::size_t base = std::size_t(ml) * stride;
  Complex* psi = m_psi.data() + base;
  const Complex* nlp = m_nl_prev.data() + base;
  const double *e = m_e.data() + base, *qp = m_qp.data() + base, *sd = m_sd.data() + base;
  const double* q = m_q.data() + base;
  if (st.q_first) {
    for (int n = 0; n < ny; ++n) st.q_first[n] = e[n] == 0 ? 0.0 : m_set.dt * phi1(m_rate[base + n] * m_set.dt);
    q = st.q_first;
  }
  if (st.etd2 && nl != m_nl.data() + base)
    std::memcpy(static_cast<void*>(m_nl.data() + base), nl, sizeof(Complex) * std::size_t(ny));
  const ColumnArgs args{ny, psi, nl, nlp, xi, e, q, qp, sd};
  if (st.use_prev) {
    if (m_noisy)
      update_column<true, true>(isa, args);
    else
      update_column<true, false>(isa, args);
  } else {
    if (m_noisy)
      update_column<false, true>(isa, args);
    else
      update_column<false, false>(isa, args);
  }
}

void Solver::to_real_space() {
  m_fft.backward(m_psi.data());
  const double inv_n = 1.0 / double(m_set.grid.points());
  for (int jl = 0; jl < m_fft.rows(); ++jl) {
    double* r = m_fft.real() + std::size_t(jl) * m_fft.real_stride();
    for (int i = 0; i < m_set.grid.nx; ++i) r[i] *= inv_n;
  }
}

std::vector<double> Solver::gather_field(int root) {
  to_real_space();
  return m_fft.gather_real(root);
}

double Solver::lyapunov_density() {
  const Grid& g = m_set.grid;
  const double n2 = double(g.points()) * double(g.points());
  // Quadratic part per kx column: sum_n w (-L) |psi_hat|^2 / 2 (w = 2 for the columns standing for
  // their conjugates too).
  std::vector<double> cols(std::size_t(m_fft.cols()));
  for (int ml = 0; ml < m_fft.cols(); ++ml) {
    const int m = m_fft.col_start() + ml;
    const double w = (m == 0 || 2 * m == g.nx) ? 1.0 : 2.0;
    double s = 0;
    for (int n = 0; n < g.ny; ++n) {
      const std::size_t i = std::size_t(ml) * m_fft.spec_stride() + n;
      s += -m_rate[i] * std::norm(m_psi[i]);
    }
    cols[ml] = 0.5 * w * s / n2;
  }
  const double quad = ordered_sum(m_fft.comm(), cols, m_fft.cols(), 1)[0];
  to_real_space();
  std::vector<double> rows(std::size_t(m_fft.rows()));
  for (int jl = 0; jl < m_fft.rows(); ++jl) {
    const double* r = m_fft.real() + std::size_t(jl) * m_fft.real_stride();
    double s = 0;
    for (int i = 0; i < g.nx; ++i) {
      const double p2 = r[i] * r[i];
      s += 0.25 * p2 * p2;
    }
    rows[jl] = s / double(g.points());
  }
  const double quartic = ordered_sum(m_fft.comm(), rows, m_fft.rows(), 1)[0];
  return quad + quartic;
}

}  // namespace sh
