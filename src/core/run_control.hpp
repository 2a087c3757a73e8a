#pragma once
// Run control shared by every solver: where results go, whether to resume, how many checkpoints to
// keep. Declared once here (options -output, -restart, -checkpoint_keep, -progress_interval) so that
// every model and every job script (jobs/) uses the same names. Cadences (every how many steps or
// cycles to checkpoint or write fields) are the models' own options, in their own units.
#include <string>

#include "core/parameters.hpp"

namespace core {

const ParamTable& run_table();

struct RunControl {
  std::string output;             // output directory (created by the solver after the options are valid)
  std::string restart;            // "" (fresh run), "latest" (newest checkpoint in <output>/checkpoints) or a file
  int checkpoint_keep = 3;        // newest checkpoints kept
  double progress_interval = 10;  // seconds of wall time between progress lines

  static RunControl from_config(const Config& cfg);
  std::string results_path() const { return output + "/results.h5"; }
  std::string checkpoint_dir() const { return output + "/checkpoints"; }
};

}  // namespace core
