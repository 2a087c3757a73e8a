#pragma once
// The stochastic Swift-Hohenberg equation on a periodic grid, pseudo-spectral on a slab-decomposed FFT:
//   d psi/dt = [eps - (1 + lap)^2] psi - psi^3 + eta,   <eta(x,t) eta(x',t')> = 2 F delta(x - x') delta(t - t').
// The linear part is diagonal in Fourier space and integrated exactly (etd1, etd2) or implicitly
// (semi_implicit); the cubic is evaluated on the grid and taken explicitly; the noise is added per mode
// (sh/noise.hpp, sh/time_scheme.hpp). One step costs one inverse and one forward 2D FFT.
//
// State: psi_hat in the transposed spectral layout of SlabFft (unnormalised DFT), the step counter
// (time = step dt, never accumulated) and, for etd2, the previous step's nonlinear term. Together with
// the settings and the seed this is everything a restart needs; the noise of step n is keyed by n.
// Collective on the communicator for step(), the initial conditions and the reductions.
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.hpp"
#include "sh/grid.hpp"
#include "sh/noise.hpp"
#include "sh/slab_fft.hpp"
#include "sh/time_scheme.hpp"

namespace sh {

struct SolverSettings {
  Grid grid;
  double eps = 0;    // bifurcation parameter
  double noise = 0;  // F (>= 0)
  double dt = 0.5;
  Scheme scheme = Scheme::etd1;
  bool dealias = false;  // 2/3 rule on the cubic term (a check; the paper's scheme has none)
  std::uint64_t seed = 1;
  NoiseGenerator noise_generator = NoiseGenerator::philox4x32_bm;  // normals of the noise (sh/noise.hpp)
  Isa isa = best_isa();  // SIMD kernels of the noise and the update (all give the same bits; tests set it)
  // Above this local spectrum size (bytes) the update is fused with the forward transform (Solver::step;
  // the same bits either way; tests set 0 or SIZE_MAX to compare the two).
  std::size_t fuse_bytes = std::size_t(256) << 10;
};

class Solver {
 public:
  Solver(MPI_Comm comm, const SolverSettings& s);

  const SolverSettings& settings() const { return m_set; }
  const Grid& grid() const { return m_set.grid; }
  SlabFft& fft() { return m_fft; }
  const SlabFft& fft() const { return m_fft; }
  std::int64_t step_index() const { return m_step; }
  double time() const { return double(m_step) * m_set.dt; }

  // Initial conditions (set the state at step 0; collective).
  void set_field(const std::function<double(int i, int j)>& psi);  // psi at grid point (i dx, j dy)
  void set_random(double amplitude);                       // white noise of rms `amplitude` (Philox stream sh_initial)
  void set_stripes(double amplitude, int mx, int my = 0);  // amplitude cos(2 pi (mx x/lx + my y/ly))

  void step();  // one time step (collective)
  void run(std::int64_t steps) {
    for (std::int64_t s = 0; s < steps; ++s) step();
  }

  // The spectrum psi_hat (transposed layout: local column ml, ky index n at ml * spec_stride() + n).
  Complex* spectrum() { return m_psi.data(); }
  const Complex* spectrum() const { return m_psi.data(); }
  const double* rates() const { return m_rate.data(); }  // L_k per local mode (same layout)

  // psi on the real-space grid: backward transform into fft().real(), scaled to psi (collective).
  void to_real_space();
  std::vector<double> gather_field(int root = 0);  // psi in natural order on root (collective)

  // Lyapunov functional per area, L/(lx ly) = <(1/2) psi (-eps + (1 + lap)^2) psi + psi^4/4>, computed
  // with the spectral operator (collective, rank-count independent).
  double lyapunov_density();

  // Restart support: the state beyond psi_hat (etd2's previous nonlinear term) and the counter.
  bool has_previous_nonlinear() const { return m_have_prev; }
  Complex* previous_nonlinear() { return m_nl_prev.data(); }
  const Complex* previous_nonlinear() const { return m_nl_prev.data(); }
  void restore(std::int64_t step, bool have_prev) {
    m_step = step;
    m_have_prev = have_prev;
  }

 private:
  // One step's settings for the column updates; q_first: etd2's first-step coefficients (scratch).
  struct StepState {
    Solver* solver;
    bool etd2, use_prev;
    double* q_first;
  };
  // psi <- e psi + q N (+ q' N_prev) (+ sd xi) on local column ml, given that column of N = DFT(-psi^3).
  void update(const StepState& st, int ml, const Complex* nl);

  SolverSettings m_set;
  SlabFft m_fft;
  core::Philox m_noise_rng, m_init_rng;
  core::Philox4x32 m_noise_rng32;
  AlignedBuffer<Complex> m_psi, m_nl, m_nl_prev;
  AlignedBuffer<double> m_rate, m_e, m_q, m_qp, m_sd;
  std::vector<Complex> m_xi;
  bool m_have_prev = false;
  bool m_noisy = false;
  std::int64_t m_step = 0;
};

}  // namespace sh
