#pragma once
// Checkpoints: everything needed for an exact restart, in one HDF5 file per checkpoint.
//
// Files are <dir>/<model>-<counter, 9 digits>.h5. Writing goes to a temporary name in the same
// directory, is flushed and closed, then renamed over the final name (rename is atomic), and only then
// are checkpoints beyond the newest `keep` deleted. A crash at any point leaves the previous checkpoints
// intact. Every checkpoint carries its provenance (configuration, code version) and the step/time it
// holds; the model's own data (fields in natural order, particles in id order, counters) are written
// by the caller through the H5File.
//
// Layout of a checkpoint: /provenance and /config (io::write_provenance), /checkpoint with attributes
// model, counter and complete (= 1, written after the fill), then whatever the fill writes (by
// convention the time as /checkpoint@time, fields, particles, RNG counters, series sample count).
// PETSc Vecs can be added inside the fill through H5File::with_file_closed (docs/io.md).
#include <functional>
#include <optional>
#include <string>

#include "core/parameters.hpp"
#include "io/h5file.hpp"

namespace io {

struct CheckpointInfo {
  std::string path;
  long long counter = 0;  // step or cycle index it holds
};

class Checkpointer {
 public:
  Checkpointer(MPI_Comm comm, std::string dir, std::string model, int keep);

  // keep >= 1: how many checkpoints (the newest) to keep; keep = 0 keeps all. The directory is created
  // on the first write.
  //
  // Writes checkpoint `counter` atomically; `fill` writes the model's data. Collective. The file is
  // written as <final>.tmp, closed, fsync'ed, renamed; then older checkpoints beyond `keep` are
  // deleted. Checkpoints with a higher counter than this one are deleted too: they belong to a branch
  // of the run abandoned by restarting from an older file, and -restart latest must not return to it
  // (the directory holds one history, the run writing it). If `fill` throws a collective core::Error, the
  // temporary file is removed and the error rethrown: no final file, earlier checkpoints untouched.
  // (Any other exception cannot be cleaned up collectively; rank 0 removes the temporary file if it
  // was the one that threw, and run_main aborts the job.)
  CheckpointInfo write(long long counter, const core::Config& config, const std::function<void(H5File&)>& fill);

  // The newest complete checkpoint in the directory, if any (temporary files and other models' files
  // are ignored; the highest counter wins). Collective: rank 0 reads the directory, all ranks get its
  // answer.
  std::optional<CheckpointInfo> latest() const;

  // Resolves a -restart argument: "latest" (newest in the directory; error if none) or a file path
  // (error if it does not exist or is not a complete checkpoint of this model). Collective.
  CheckpointInfo resolve(const std::string& restart) const;

  // Final path of checkpoint `counter`: <dir>/<model>-<counter, 9 digits>.h5. Local.
  std::string path_for(long long counter) const;

  const std::string& dir() const { return m_dir; }

 private:
  MPI_Comm m_comm;
  std::string m_dir, m_model;
  int m_keep;
};

// The options that drive checkpoints (-output, -restart, -checkpoint_keep) are declared once, in
// core::run_table() (core/run_control.hpp); cadences are the models' own options.

// Opens a checkpoint for reading and checks that its configuration agrees with `config` in every
// parameter that a restart may not change; throws core::Error listing the conflicts (each as
// "-name (checkpoint value vs current value)"). Also an error: another model's checkpoint, an
// incomplete one, or a counter that differs from info.counter. A parameter the checkpoint does not
// hold (declared after it was written) conflicts only if its current value is not the default.
H5File open_checkpoint(MPI_Comm comm, const CheckpointInfo& info, const std::string& model, const core::Config& config);

// Opens `path` for reading as a complete checkpoint of `model`, without comparing configurations (an initial
// state taken from another run); throws core::Error starting with `where` if the file does not exist, is not a
// complete checkpoint, or was written by another model. Collective.
H5File open_model_checkpoint(MPI_Comm comm, const std::string& path, const std::string& model,
                             const std::string& where);

}  // namespace io
