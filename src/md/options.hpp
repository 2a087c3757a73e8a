#pragma once
// The md_ options (YAML section `md:` of a scene) and the engine configuration they resolve to.
//
// Every MD parameter is declared once in param_table(); Settings::from_config() converts and
// cross-checks them together with the scene (core::Scene) and throws core::Error naming the option, so
// a rejected configuration writes nothing. The modes the analytic tests need (constant restitution,
// elastic, gravity off, fixed or no plate) are options too: a scene switches on only the physics it
// uses, visibly in its `md:` section.
#include <string>

#include "core/parameters.hpp"
#include "core/scene.hpp"
#include "md/engine.hpp"

namespace md {

const core::ParamTable& param_table();

struct Settings {
  EngineConfig engine;  // box, plate, walls, restitution, resting rule, validation
  double period = 0;    // plate period T [sqrt(sigma/g)] (1 if there is no sinusoidal plate)
  // Initial condition.
  double init_spacing = 1.1;      // lattice spacing of the loose initial packing [sigma]
  double init_temperature = 0.1;  // velocity variance per component [g sigma]
  double init_height = 0;         // bottom of the packing [sigma] (0: just above the plate's top)
  std::string initial_state;      // MD checkpoint whose grains start the run (empty: the packing)
  double initial_kick = 0;        // with initial_state: V of the added vertical velocity V cos(2 pi m x/lx)
  int initial_kick_mode = 2;      // m of that kick
  // Observables and output.
  double bin_size2 = 2;             // second z_cm binning [sigma] (0: none)
  int profile_phases = 8;           // phases per cycle of the vertical profiles
  double profile_dz = 0.25;         // profile bin height [sigma]
  double profile_height = 40;       // profiles cover 0 <= z < profile_height [sigma]
  long long fields_every = 1;       // write the z_cm fields every this many samples (0: last only)
  long long checkpoint_every = 50;  // cycles between checkpoints (0: only at the end and on signals)
  long long stop_at = 0;            // stop (with a checkpoint) after this cycle (0: run to the end)
  int reorder_every = 1;            // cycles between locality re-indexings of the particles (0: never)

  static Settings from_config(const core::Config& cfg, const core::Scene& scene);
};

}  // namespace md
