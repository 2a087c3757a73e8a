// SH step cost against the cost of its two FFTs, measured in the same run (docs/benchmarks.md, "sh").
//   mpiexec -n <1|2> bench_sh_step [grid ...]       (default grids: 42 1024)
// For each square grid: the median time of a forward + backward transform pair of sh::SlabFft (the
// rank-independent transform the solver uses), of plain fftw_mpi r2c/c2r 2D transforms with transposed
// output (FFTW_ESTIMATE and FFTW_MEASURE), and of one solver step without noise (F = 0) and with noise
// (F = 1.2e-2, the paper's value) with each noise generator (-sh_noise_generator philox4x32, the
// default, and the original philox4x64), and the noise draws alone (all local columns of one step) for
// philox4x32 with the AVX2 and the generic kernel and for philox4x64. Ratios: step / FFT pair (target
// <= 1.3), SlabFft / fftw_mpi.
#include <fftw3-mpi.h>
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "core/units.hpp"
#include "sh/noise.hpp"
#include "sh/solver.hpp"

namespace {

// Seconds per call of each of `fs`, medians over `reps` rounds; within a round the candidates run one
// after the other (batches of `iters` calls), so a change of the machine's load affects them alike.
std::vector<double> interleaved_medians(MPI_Comm comm, int reps, int iters,
                                        const std::vector<std::function<void()>>& fs) {
  std::vector<std::vector<double>> t(fs.size());
  for (const auto& f : fs) f();  // warm up
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k < fs.size(); ++k) {
      MPI_Barrier(comm);
      const double t0 = MPI_Wtime();
      for (int i = 0; i < iters; ++i) fs[k]();
      MPI_Barrier(comm);
      t[k].push_back((MPI_Wtime() - t0) / iters);
    }
  std::vector<double> med;
  for (auto& v : t) {
    std::sort(v.begin(), v.end());
    double m = v[v.size() / 2];
    MPI_Bcast(&m, 1, MPI_DOUBLE, 0, comm);
    med.push_back(m);
  }
  return med;
}

// Plain fftw_mpi r2c + c2r 2D pair with transposed intermediate layout.
struct FftwMpiPair {
  double* in = nullptr;
  fftw_complex* out = nullptr;
  fftw_plan fwd = nullptr, bwd = nullptr;
  FftwMpiPair(MPI_Comm comm, int n, unsigned flags) {
    ptrdiff_t local_n0, start0, local_n1, start1;
    const ptrdiff_t alloc =
        fftw_mpi_local_size_2d_transposed(n, n / 2 + 1, comm, &local_n0, &start0, &local_n1, &start1);
    in = fftw_alloc_real(2 * alloc);
    out = fftw_alloc_complex(alloc);
    fwd = fftw_mpi_plan_dft_r2c_2d(n, n, in, out, comm, flags | FFTW_MPI_TRANSPOSED_OUT);
    bwd = fftw_mpi_plan_dft_c2r_2d(n, n, out, in, comm, flags | FFTW_MPI_TRANSPOSED_IN);
    for (ptrdiff_t i = 0; i < 2 * alloc; ++i) in[i] = std::sin(0.1 * double(i));
  }
  void run() {
    fftw_execute(fwd);
    fftw_execute(bwd);
  }
  ~FftwMpiPair() {
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(bwd);
    fftw_free(in);
    fftw_free(out);
  }
};

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  fftw_mpi_init();
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::vector<int> grids;
  for (int i = 1; i < argc; ++i) grids.push_back(std::atoi(argv[i]));
  if (grids.empty()) grids = {42, 1024};
  if (rank == 0)
    std::printf("%6s %5s %11s %11s %11s %11s %11s %11s %11s %11s %11s %7s %7s %7s %9s %9s\n", "grid", "ranks",
                "fft_pair_s", "fftw_est", "fftw_meas", "step_F0_s", "step_F32_s", "step_F64_s", "noise32", "noise32gen",
                "noise64", "F0/fft", "F32/fft", "F64/fft", "ours/fftw", "steps/s");
  for (int n : grids) {
    const int iters = std::max(1, int(2e6 / (double(n) * n)));
    const int reps = 15;
    sh::SolverSettings set;
    set.grid.nx = set.grid.ny = n;
    set.grid.lx = set.grid.ly = 2 * core::pi * n / 21.0;  // the paper's resolution, 21 points per wavelength
    set.eps = 0.1;
    set.dt = 0.5;
    set.noise = 0;
    sh::Solver quiet(comm, set);
    quiet.set_random(0.1);
    set.noise = 1.2e-2;
    set.noise_generator = sh::NoiseGenerator::philox4x32;
    sh::Solver noisy(comm, set);
    noisy.set_random(0.1);
    set.noise_generator = sh::NoiseGenerator::philox4x64;
    sh::Solver noisy64(comm, set);
    noisy64.set_random(0.1);
    // The noise of one step alone (every local column), as the solver draws it.
    const core::Philox4x32 rng32(1, core::Stream::sh_noise);
    const core::Philox rng64(1, core::Stream::sh_noise);
    std::vector<sh::Complex> xi(static_cast<std::size_t>(n));
    std::uint64_t draw_step = 0;
    auto draw = [&](int which) {
      const sh::SlabFft& f = noisy.fft();
      for (int ml = 0; ml < f.cols(); ++ml) {
        const int m = f.col_start() + ml;
        if (which == 0) sh::draw_column_noise(rng32, draw_step, n, n, m, xi.data(), sh::best_isa());
        if (which == 1) sh::draw_column_noise(rng32, draw_step, n, n, m, xi.data(), sh::Isa::generic);
        if (which == 2) sh::draw_column_noise(rng64, draw_step, n, n, m, xi.data());
      }
      ++draw_step;
    };
    auto spec = quiet.fft().make_spectrum();
    sh::SlabFft& fft = quiet.fft();
    fft.forward(spec.data());
    FftwMpiPair est(comm, n, FFTW_ESTIMATE), meas(comm, n, FFTW_MEASURE);
    const auto t =
        interleaved_medians(comm, reps, iters,
                            {[&] {
                               fft.backward(spec.data());
                               fft.forward(spec.data());
                             },
                             [&] { est.run(); }, [&] { meas.run(); }, [&] { quiet.step(); }, [&] { noisy.step(); },
                             [&] { noisy64.step(); }, [&] { draw(0); }, [&] { draw(1); }, [&] { draw(2); }});
    if (rank == 0)
      std::printf(
          "%6d %5d %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g %7.3f %7.3f %7.3f %9.3f %9.4g\n", n,
          size, t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[3] / t[0], t[4] / t[0], t[5] / t[0],
          t[0] / std::min(t[1], t[2]), 1.0 / t[4]);
    if (rank == 0 && n == grids.back()) std::printf("noise kernel: %s\n", sh::isa_name(sh::best_isa()).c_str());
  }
  fftw_mpi_cleanup();
  MPI_Finalize();
  return 0;
}
