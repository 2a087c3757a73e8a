#include "sh/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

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
  m_xi.assign(std::size_t(g.ny), Complex(0, 0));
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

void Solver::nonlinear(Complex* out) {
  m_fft.backward(m_psi.data());
  const double inv_n = 1.0 / double(m_set.grid.points());
  const int nx = m_set.grid.nx;
  for (int jl = 0; jl < m_fft.rows(); ++jl) {
    double* r = m_fft.real() + std::size_t(jl) * m_fft.real_stride();
    for (int i = 0; i < nx; ++i) {
      const double p = r[i] * inv_n;
      r[i] = -(p * p * p);
    }
  }
  m_fft.forward(out);
}

namespace {

// psi <- e psi + q N (+ q' N_prev) (+ sd xi) for the modes of one column: the common cases get
// branch-free loops (Prev, Noise fixed) that the compiler vectorises; psi is read and written once.
template <bool Prev, bool Noise>
void update_column(int ny, Complex* psi, const Complex* nl, const Complex* nlp, const double* e, const double* q,
                   const double* qp, const double* sd, const Complex* xi) {
  for (int n = 0; n < ny; ++n) {
    double re = e[n] * psi[n].real() + q[n] * nl[n].real();
    double im = e[n] * psi[n].imag() + q[n] * nl[n].imag();
    if constexpr (Prev) {
      re += qp[n] * nlp[n].real();
      im += qp[n] * nlp[n].imag();
    }
    if constexpr (Noise) {
      re += sd[n] * xi[n].real();
      im += sd[n] * xi[n].imag();
    }
    psi[n] = Complex(re, im);
  }
}

}  // namespace

void Solver::step() {
  nonlinear(m_nl.data());
  const bool etd2 = m_set.scheme == Scheme::etd2;
  const bool use_prev = etd2 && m_have_prev;
  const bool first_etd2 = etd2 && !m_have_prev;
  const std::size_t stride = m_fft.spec_stride();
  const int nx = m_set.grid.nx, ny = m_set.grid.ny;
  const bool philox32 = m_set.noise_generator == NoiseGenerator::philox4x32;
  const Isa isa = best_isa();
  // etd2 has no N^{n-1} on its first step: that step is etd1 (q = dt phi1(L dt)).
  std::vector<double> q_first;
  for (int ml = 0; ml < m_fft.cols(); ++ml) {
    const int m = m_fft.col_start() + ml;
    if (m_noisy) {
      if (philox32)
        draw_column_noise(m_noise_rng32, std::uint64_t(m_step), nx, ny, m, m_xi.data(), isa);
      else
        draw_column_noise(m_noise_rng, std::uint64_t(m_step), nx, ny, m, m_xi.data());
    }
    const std::size_t base = std::size_t(ml) * stride;
    Complex* psi = m_psi.data() + base;
    const Complex* nl = m_nl.data() + base;
    const Complex* nlp = m_nl_prev.data() + base;
    const double *e = m_e.data() + base, *qp = m_qp.data() + base, *sd = m_sd.data() + base;
    const double* q = m_q.data() + base;
    if (first_etd2) {
      q_first.resize(std::size_t(ny));
      for (int n = 0; n < ny; ++n) q_first[n] = e[n] == 0 ? 0.0 : m_set.dt * phi1(m_rate[base + n] * m_set.dt);
      q = q_first.data();
    }
    const Complex* xi = m_xi.data();
    if (use_prev) {
      if (m_noisy)
        update_column<true, true>(ny, psi, nl, nlp, e, q, qp, sd, xi);
      else
        update_column<true, false>(ny, psi, nl, nlp, e, q, qp, sd, xi);
    } else {
      if (m_noisy)
        update_column<false, true>(ny, psi, nl, nlp, e, q, qp, sd, xi);
      else
        update_column<false, false>(ny, psi, nl, nlp, e, q, qp, sd, xi);
    }
  }
  if (etd2) {
    std::swap(m_nl, m_nl_prev);
    m_have_prev = true;
  }
  ++m_step;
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
