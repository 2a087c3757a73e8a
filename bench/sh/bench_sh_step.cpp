// SH step cost against the cost of its two FFTs, measured in the same run (docs/benchmarks.md, "sh").
//   mpiexec -n <1|2> bench_sh_step [grid ...]       (default grids: 42 1024)
// For each square grid: the median time of a forward + backward transform pair of sh::SlabFft (the
// rank-independent transform the solver uses), of plain fftw_mpi r2c/c2r 2D transforms with transposed
// output (FFTW_ESTIMATE and FFTW_MEASURE), and of one solver step without noise (F = 0) and with noise
// (F = 1.2e-2, the paper's value) with each noise generator (-sh_noise_generator philox4x32 on every
// SIMD kernel this CPU runs, the original philox4x64, and the default philox4x32_bm on the fastest
// kernel), and the noise draws alone
// (all local columns of one step). Ratios: each candidate / FFT pair (target for a step: <= 1.3),
// SlabFft / fftw_mpi.
#include <fftw3-mpi.h>
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "sh/noise.hpp"
#include "sh/solver.hpp"

namespace {

// Seconds per call of each of `fs`: the median and the minimum over `reps` rounds; within a round the
// candidates run one after the other (batches of `iters` calls, each after one untimed call: a solver
// steps repeatedly on warm data, so the timing should not include reloading what the other candidates
// evicted), so a change of the machine's load affects them alike. The minimum is the least disturbed
// round of each candidate (a check on the medians when the shared machine is loaded).
struct Timings {
  std::vector<double> median, min;
};
Timings interleaved_timings(MPI_Comm comm, int reps, int iters, const std::vector<std::function<void()>>& fs) {
  std::vector<std::vector<double>> t(fs.size());
  for (const auto& f : fs) f();  // warm up
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k < fs.size(); ++k) {
      fs[k]();  // untimed: brings the candidate's data back into cache (the others evicted it)
      MPI_Barrier(comm);
      const double t0 = MPI_Wtime();
      for (int i = 0; i < iters; ++i) fs[k]();
      MPI_Barrier(comm);
      t[k].push_back((MPI_Wtime() - t0) / iters);
    }
  Timings out;
  for (auto& v : t) {
    std::sort(v.begin(), v.end());
    double m[2] = {v[v.size() / 2], v[0]};
    MPI_Bcast(m, 2, MPI_DOUBLE, 0, comm);
    out.median.push_back(m[0]);
    out.min.push_back(m[1]);
  }
  return out;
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
  // Kernels of the philox4x32 noise this CPU runs (the solver uses the first).
  std::vector<sh::Isa> isas;
  for (const sh::Isa isa : {sh::Isa::avx512, sh::Isa::avx2, sh::Isa::generic})
    if (sh::isa_available(isa)) isas.push_back(isa);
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
    std::vector<std::unique_ptr<sh::Solver>> noisy;  // philox4x32 on each kernel, then philox4x64
    for (const sh::Isa isa : isas) {
      set.isa = isa;
      noisy.push_back(std::make_unique<sh::Solver>(comm, set));
    }
    set.isa = sh::best_isa();
    set.noise_generator = sh::NoiseGenerator::philox4x64;
    noisy.push_back(std::make_unique<sh::Solver>(comm, set));
    set.noise_generator = sh::NoiseGenerator::philox4x32_bm;  // the table-free Box-Muller, best kernel
    sh::Solver bm(comm, set);
    bm.set_random(0.1);
    for (auto& s : noisy) s->set_random(0.1);
    // The noise of one step alone (every local column), drawn as the solver draws it.
    const core::Philox4x32 rng32(1, core::Stream::sh_noise);
    const core::Philox rng64(1, core::Stream::sh_noise);
    const int chunk = std::max(1, 2048 / n);  // columns per draw, as in sh::Solver::step
    std::vector<sh::Complex> xi(static_cast<std::size_t>(chunk * n));
    std::uint64_t draw_step = 0;
    const sh::SlabFft& f = quiet.fft();
    auto draw32 = [&](sh::Isa isa, sh::Normals normals) {
      for (int ml = 0; ml < f.cols(); ml += chunk) {
        const int m = f.col_start() + ml, cols = std::min(chunk, f.cols() - ml);
        sh::draw_columns_noise(rng32, draw_step, n, n, m, cols, xi.data(), isa, normals);
      }
      ++draw_step;
    };
    auto draw64 = [&] {
      for (int ml = 0; ml < f.cols(); ++ml)
        sh::draw_column_noise(rng64, draw_step, n, n, f.col_start() + ml, xi.data());
      ++draw_step;
    };
    auto spec = quiet.fft().make_spectrum();
    sh::SlabFft& fft = quiet.fft();
    fft.forward(spec.data());
    FftwMpiPair est(comm, n, FFTW_ESTIMATE), meas(comm, n, FFTW_MEASURE);
    std::vector<std::string> names = {"fft pair (SlabFft)", "fftw_mpi ESTIMATE", "fftw_mpi MEASURE", "step F = 0"};
    std::vector<std::function<void()>> fs = {[&] {
                                               fft.backward(spec.data());
                                               fft.forward(spec.data());
                                             },
                                             [&] { est.run(); }, [&] { meas.run(); }, [&] { quiet.step(); }};
    for (std::size_t k = 0; k < isas.size(); ++k) {
      names.push_back("step F philox4x32 " + sh::isa_name(isas[k]));
      fs.push_back([&, k] { noisy[k]->step(); });
    }
    names.push_back("step F philox4x64");
    fs.push_back([&] { noisy.back()->step(); });
    names.push_back("step F philox4x32_bm " + sh::isa_name(isas[0]));
    fs.push_back([&] { bm.step(); });
    for (const sh::Isa isa : isas) {
      names.push_back("noise only philox4x32 " + sh::isa_name(isa));
      fs.push_back([&, isa] { draw32(isa, sh::Normals::ziggurat); });
    }
    names.push_back("noise only philox4x32_bm " + sh::isa_name(isas[0]));
    fs.push_back([&] { draw32(isas[0], sh::Normals::box_muller); });
    names.push_back("noise only philox4x64");
    fs.push_back(draw64);
    const Timings tm = interleaved_timings(comm, reps, iters, fs);
    const auto& t = tm.median;
    if (rank == 0) {
      std::printf("grid %d^2, %d rank(s): s per call (median, min of %d rounds), ratio to the fft pair (median, min)\n",
                  n, size, reps);
      for (std::size_t k = 0; k < t.size(); ++k)
        std::printf("  %-30s %11.4g %11.4g %7.3f %7.3f\n", names[k].c_str(), t[k], tm.min[k], t[k] / t[0],
                    tm.min[k] / tm.min[0]);
      std::printf("  SlabFft / best fftw_mpi: %.3f; steps/s (default noise, philox4x32_bm): %.4g\n",
                  t[0] / std::min(t[1], t[2]), 1.0 / t[5 + isas.size()]);
    }
  }
  fftw_mpi_cleanup();
  MPI_Finalize();
  return 0;
}
