#pragma once
// The continuum model's options (prefix cont_, the `cont:` section of a scene file), declared once, and
// the typed settings the driver builds from them together with the scene (core::Scene) and the run
// control (core::RunControl). docs/continuum.md has the table with the reasons for each default.
#include <string>

#include "continuum/solver.hpp"
#include "core/parameters.hpp"
#include "core/run_control.hpp"
#include "core/scene.hpp"

namespace continuum {

const core::ParamTable& options_table();

enum class Lateral { resolved, uniform };

struct RunSettings {
  SolverSettings solver;
  Lateral lateral = Lateral::resolved;
  double dx = 2;       // horizontal cell edge = pattern bin edge [sigma]
  double height = 80;  // ceiling above the plate [sigma]
  int nx = 1, ny = 1, nz = 160;
  double initial_temperature = 0.1;
  double initial_noise = 0.01;
  std::string initial_state;           // a checkpoint whose /state is the initial condition (empty: the slab)
  std::string initial_md;              // an MD checkpoint whose grains give the initial condition (empty: none)
  double initial_md_smoothing = 0.35;  // vertical filter of the -cont_initial_md state [sigma]
  double initial_md_min_density = 0;   // the -cont_initial_md state's detached-mass threshold [sigma^-3]
  double initial_state_noise = 0;      // relative amplitude of the column perturbation of a loaded state
  int initial_mode = 0;                // 0: random columns; m >= 1: the (m, 0) lateral mode (linear-stability runs)
  int profile_phases = 8;
  bool profiles = false;
  bool floor_conserve = true;  // remove the density floor's mass at every cycle's end (Solver::restore_mass)
  double profile_dz = 0.5;
  double profile_height = 40;
  long long zcm_every = 1;          // cycles between z_cm(x, y) fields in the results file (0: none)
  long long fields_every = 0;       // cycles between 3-D field snapshots (0: none)
  long long checkpoint_every = 50;  // cycles between checkpoints (0: only at the end / on signals)

  // Validates the combination (grid divides the box, ...); throws core::Error naming the option.
  static RunSettings from_config(const core::Config& cfg, const core::Scene& scene);
};

}  // namespace continuum
