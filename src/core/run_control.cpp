#include "core/run_control.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "core/log.hpp"

namespace core {

const ParamTable& run_table() {
  static const ParamTable t = [] {
    ParamTable r("run control (output, restart, checkpoints, progress)", "");
    r.text("output", "out", "output directory: results.h5, checkpoints/, fields")
        .restartable()
        .text("restart", "", "resume from a checkpoint: 'latest' (newest in <output>/checkpoints) or a file")
        .restartable()
        .integer("checkpoint_keep", 3, "1", "number of newest checkpoints kept", Range::closed(1, 1000))
        .restartable()
        .real("progress_interval", 10, "s", "wall-clock seconds between progress lines", Range::nonnegative())
        .restartable();
    return r;
  }();
  return t;
}

RunControl RunControl::from_config(const Config& cfg) {
  RunControl r;
  r.output = cfg.text("output");
  r.restart = cfg.text("restart");
  r.checkpoint_keep = static_cast<int>(cfg.integer("checkpoint_keep"));
  r.progress_interval = cfg.real("progress_interval");
  return r;
}

bool restart_discards_window(long long done, long long held, long long transient, const char* option) {
  const long long wanted = std::max(0LL, done - transient);
  if (held == wanted) return false;
  if (wanted == 0) return true;
  throw Error("-" + std::string(option) + " " + std::to_string(transient) + ": the checkpoint after " +
              std::to_string(done) + " averaged the last " + std::to_string(held) +
              "; a restart may keep the transient or end it at or after " + std::to_string(done));
}

void create_output_dir(MPI_Comm comm, const std::string& dir, const std::string& what) {
  int ok = 1;
  std::string why;
  if (comm_rank(comm) == 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) ok = 0, why = ec.message();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  if (!ok) throw Error("cannot create the " + what + " " + dir + (why.empty() ? "" : ": " + why));
}

}  // namespace core
