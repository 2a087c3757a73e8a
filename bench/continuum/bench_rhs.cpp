// RHS throughput of the continuum kernel against the memory-bandwidth roofline of the same machine,
// measured in the same run (docs/benchmarks.md, "continuum").
//
// The RHS reads the 5 conserved values of every cell (with ghosts) and writes 5 values: at least
// 80 bytes of traffic per cell update. A STREAM triad a[i] = b[i] + s c[i] over arrays of 5 N doubles
// (24 bytes per element, 3 arrays: the same footprint as state + RHS + workspace) gives the
// bandwidth B; the roofline is B / 80 bytes cell updates per second. Reported: median of repeats.
//
// Every kernel variant (the face-by-face reference, the vectorised kernel for SSE2, AVX2, AVX-512) is
// timed in the same run, repeats interleaved, and compared with the reference bit for bit.
//
//   bench_continuum_rhs [-nx 21 -ny 21 -nz 160 -reps 7]        (1 rank; run under mpiexec for more)
//   bench_continuum_rhs -flux muscl_z -variant avx512 -lateral_shock 0   (one scheme, one kernel, k2)
//   bench_continuum_rhs -flux muscl_z -hydrostatic 1     (the well-balanced z faces)
#include <petscsys.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "continuum/boundary.hpp"
#include "continuum/rhs.hpp"
#include "continuum/solver.hpp"
#include "core/app.hpp"
#include "core/log.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A layer-like state: dense at the bottom, near vacuum on top, some motion.
void layer(continuum::Solver& s) {
  const auto& st = s.settings();
  s.set_state([&](int i, int j, int k, double* U) {
    const double z = (k + 0.5) * st.model.spacing[2];
    const double n = 1e-6 + 1.0 * std::exp(-z / 3.0) * (1 + 0.01 * std::sin(0.3 * i + 0.2 * j));
    const double uz = 0.3 * std::sin(0.1 * z), T = 0.2 + 0.05 * z;
    U[0] = n;
    U[1] = 0.01 * n;
    U[2] = -0.02 * n;
    U[3] = n * uz;
    U[4] = n * (0.5 * (uz * uz + 0.0005) + 1.5 * T);
  });
}

}  // namespace

int main(int argc, char** argv) {
  return core::run_main(argc, argv, "continuum RHS benchmark", [](MPI_Comm comm) {
    PetscInt nx = 21, ny = 21, nz = 160, reps = 7;
    PetscOptionsGetInt(nullptr, nullptr, "-nx", &nx, nullptr);
    PetscOptionsGetInt(nullptr, nullptr, "-ny", &ny, nullptr);
    PetscOptionsGetInt(nullptr, nullptr, "-nz", &nz, nullptr);
    PetscOptionsGetInt(nullptr, nullptr, "-reps", &reps, nullptr);
    // -lateral_shock K2: muscl_z's sensor-switched lateral second difference (default: the model's).
    PetscReal k2 = continuum::ModelParams{}.lateral_shock;
    PetscOptionsGetReal(nullptr, nullptr, "-lateral_shock", &k2, nullptr);
    PetscReal contact = 0;  // -contact P_c: -cont_contact_pressure (the layer's bottom reaches nu ~0.55)
    PetscOptionsGetReal(nullptr, nullptr, "-contact", &contact, nullptr);
    PetscBool hydrostatic = PETSC_FALSE;  // -hydrostatic 1: -cont_hydrostatic_reconstruction
    PetscOptionsGetBool(nullptr, nullptr, "-hydrostatic", &hydrostatic, nullptr);
    // -flux NAME / -variant NAME: time only that scheme / kernel variant (profiling).
    char only_flux[32] = "", only_variant[32] = "";
    PetscOptionsGetString(nullptr, nullptr, "-flux", only_flux, sizeof only_flux, nullptr);
    PetscOptionsGetString(nullptr, nullptr, "-variant", only_variant, sizeof only_variant, nullptr);
    const int size = core::comm_size(comm);

    // STREAM triad over 3 arrays of 5 N doubles (this rank's share).
    const std::size_t cells = std::size_t(nx) * ny * nz / size;
    const std::size_t m = 5 * cells;
    std::vector<double> a(m, 0.0), b(m, 1.0), c(m, 2.0);
    std::vector<double> bw;
    for (int r = 0; r < reps; ++r) {
      MPI_Barrier(comm);
      const double t0 = now();
      for (int it = 0; it < 10; ++it) {
        const double s = 1.0 + 1e-3 * it;
        for (std::size_t i = 0; i < m; ++i) a[i] = b[i] + s * c[i];
      }
      const double dt = now() - t0;
      double t = dt, tmax;
      MPI_Allreduce(&t, &tmax, 1, MPI_DOUBLE, MPI_MAX, comm);
      bw.push_back(10.0 * 24.0 * double(m) * size / tmax);
    }
    const double B = median(bw);
    const double roofline = B / 80.0;
    core::info(comm,
               "STREAM triad (%zu doubles per array per rank, %d rank(s)): %.2f GB/s -> roofline %.3g cell updates/s",
               m, size, B * 1e-9, roofline);
    if (a[m / 2] < 0) std::printf("impossible\n");  // keep the triad

    // Each flux scheme with every kernel variant the processor runs, interleaved repeat by repeat (the
    // load of the shared machine drifts); the fast variants' results are checked bit for bit against
    // the reference kernel's.
    const continuum::RhsVariant variants[] = {continuum::RhsVariant::reference, continuum::RhsVariant::portable,
                                              continuum::RhsVariant::avx2, continuum::RhsVariant::avx512};
    for (auto flux : {continuum::FluxScheme::central, continuum::FluxScheme::rusanov, continuum::FluxScheme::muscl,
                      continuum::FluxScheme::muscl_z}) {
      const char* name = flux == continuum::FluxScheme::central   ? "central"
                         : flux == continuum::FluxScheme::rusanov ? "rusanov"
                         : flux == continuum::FluxScheme::muscl   ? "muscl"
                                                                  : "muscl_z";
      if (only_flux[0] && std::strcmp(only_flux, name) != 0) continue;
      continuum::SolverSettings st;
      st.cells = {int(nx), int(ny), int(nz)};
      st.model.spacing = {2.0, 2.0, 0.5};
      st.model.flux = flux;
      st.model.diffusivity_max = 3;
      st.model.lateral_shock = k2;
      st.model.hydrostatic_reconstruction = hydrostatic == PETSC_TRUE;
      st.model.closures.contact_pressure = contact;
      st.gravity = 1.0;
      continuum::Solver solver(comm, st);
      layer(solver);
      Vec F, Fref;
      VecDuplicate(solver.state(), &F);
      VecDuplicate(solver.state(), &Fref);
      solver.kernel().set_variant(continuum::RhsVariant::reference);
      solver.rhs(0.1, solver.state(), Fref);
      std::vector<std::vector<double>> rates(4);
      std::vector<long long> differ(4, 0);
      for (int r = 0; r < reps; ++r)
        for (int v = 0; v < 4; ++v) {
          if (!continuum::rhs_variant_supported(variants[v])) continue;
          if (only_variant[0] && v > 0 && std::strcmp(only_variant, continuum::rhs_variant_name(variants[v])) != 0)
            continue;
          solver.kernel().set_variant(variants[v]);
          MPI_Barrier(comm);
          const double t0 = now();
          for (int it = 0; it < 5; ++it) solver.rhs(0.1 * it, solver.state(), F);
          double t = now() - t0, tmax;
          MPI_Allreduce(&t, &tmax, 1, MPI_DOUBLE, MPI_MAX, comm);
          rates[v].push_back(5.0 * double(nx) * ny * nz / tmax);
          if (r == 0) {  // the last evaluation was at t = 0.4: redo at 0.1 and compare
            solver.rhs(0.1, solver.state(), F);
            const double *a = nullptr, *b = nullptr;
            PetscInt m = 0;
            VecGetLocalSize(F, &m);
            VecGetArrayRead(F, &a);
            VecGetArrayRead(Fref, &b);
            long long d = 0;
            for (PetscInt i = 0; i < m; ++i) d += a[i] != b[i];
            VecRestoreArrayRead(F, &a);
            VecRestoreArrayRead(Fref, &b);
            MPI_Allreduce(&d, &differ[v], 1, MPI_LONG_LONG, MPI_SUM, comm);
          }
        }
      VecDestroy(&F);
      VecDestroy(&Fref);
      const double R0 = median(rates[0]);  // the reference always runs (the baseline)
      for (int v = 0; v < 4; ++v) {
        if (rates[v].empty()) continue;
        const double R = median(rates[v]);
        core::info(comm,
                   "RHS %-8s %-9s %d x %d x %d: %.3g cell updates/s = %.2f%% of roofline (%.1f ns per cell per rank), "
                   "%.2fx reference, %lld values differ from it",
                   name, continuum::rhs_variant_name(variants[v]), int(nx), int(ny), int(nz), R, 100.0 * R / roofline,
                   1e9 * size / R, R / R0, differ[v]);
      }
    }
    return 0;
  });
}
