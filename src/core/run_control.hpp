#pragma once
// Run control shared by every solver: where results go, whether to resume, how many checkpoints to
// keep. Declared once here (options -output, -restart, -checkpoint_keep, -progress_interval) so that
// every model and every job script (jobs/) uses the same names. Cadences (every how many steps or
// cycles to checkpoint or write fields) are the models' own options, in their own units.
#include <mpi.h>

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

// Creates the directory `dir` (and its parents) on rank 0 of comm; collective. A failure is a
// core::Error on every rank: "cannot create the <what> <dir>: <reason>".
void create_output_dir(MPI_Comm comm, const std::string& dir, const std::string& what = "output directory");

// A restart may extend a run (more averaged units) or move its transient later. The averaging window
// restored from a checkpoint written after `done` units (cycles or steps) holds `held` units, the last
// ones before `done`. With the restart's transient, the window must hold max(0, done - transient):
// returns false if it does (keep it), true if the restarted window starts after `done` (discard what was
// restored: the new transient ends later), and throws core::Error naming -<option> otherwise (the new
// window would need samples the checkpoint does not hold). Called before anything is written.
bool restart_discards_window(long long done, long long held, long long transient, const char* option);

}  // namespace core
