#pragma once
// The continuum run: whole plate cycles of the Solver, the phase-0 pattern sample of every cycle
// (z_cm(x, y) -> pattern::analyze -> io::Series), the vertical profiles at P phases of the averaging
// cycles, checkpoints every N cycles and on SIGTERM/SIGUSR1 (io::Checkpointer; exact restart on any
// rank count), 3-D field snapshots, progress lines and the end-of-run summary.
//
// Time line: cycle c covers ((c) T, (c+1) T]; its events are the profile phases j/P (j = 1..P-1, and
// phase 0 at the cycle's end) while c is an averaging cycle, the pattern sample at phase
// -sample_phase (0: the cycle's end, labelled cycle c+1 = cycles completed), and the cycle's end.
// Samples with cycle > transient_cycles enter the averages.
#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

#include "continuum/observables.hpp"
#include "continuum/options.hpp"
#include "continuum/solver.hpp"
#include "core/parameters.hpp"
#include "core/run_control.hpp"
#include "core/scene.hpp"

namespace continuum {

struct RunSummary {
  long long cycles = 0, steps = 0, samples_averaged = 0;
  double psi2_mean = 0, psi2_sem = 0, pmax_mean = 0, pmax_sem = 0, zcm_mean = 0;
  double wall_seconds = 0;
  bool stopped = false;  // ended by SIGTERM before the last cycle
};

class Simulation {
 public:
  // cfg: the resolved configuration (scene, run control and cont_ tables).
  Simulation(MPI_Comm comm, const core::Config& cfg);
  ~Simulation();
  RunSummary run();

  const RunSettings& settings() const { return m_run; }
  Solver& solver() { return *m_solver; }

 private:
  struct State;
  // The local range [first, first + count) of the /state of -cont_initial_state, after checking that the file
  // is a complete continuum checkpoint of the same box and grid. Collective; throws core::Error naming it.
  std::vector<double> read_initial_state(const std::vector<std::uint64_t>& shape, std::uint64_t first,
                                         std::uint64_t count) const;
  // The local range [first, first + count) (values, ndof per cell) of the state made from the grains of the
  // MD checkpoint -cont_initial_md (grain_state.hpp), after checking that it is a complete MD checkpoint of
  // the same lx, ly, taken at the plate phase of t = 0, with every grain inside the grid. Collective.
  std::vector<double> read_initial_md(std::uint64_t first, std::uint64_t count) const;
  MPI_Comm m_comm;
  const core::Config& m_cfg;
  core::Scene m_scene;
  core::RunControl m_rc;
  RunSettings m_run;
  std::unique_ptr<Solver> m_solver;
  std::unique_ptr<Observables> m_obs;
};

}  // namespace continuum
