#pragma once
// The results file of one run: provenance, a table of per-sample scalars (one extendible dataset per
// column under /series), fields under /fields/<name>/<index>, and a /summary group written at the end.
// Reopened on restart and truncated back to the number of samples the checkpoint had seen, so a
// restarted run's file equals the unbroken run's.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/parameters.hpp"
#include "io/h5detail.hpp"
#include "io/h5file.hpp"

namespace io {

class Series {
 public:
  // Fresh run: creates `path` (a temporary name renamed into place by close(), so a failed run never
  // leaves a half-written results file where a good one was). Restart: reopens it and truncates every
  // column to `samples` rows.
  static Series create(MPI_Comm comm, const std::string& path, const std::string& model, const core::Config& config);
  // On reopen the file found is "<path>.tmp" if it exists (a run that was killed before close(); it
  // is renamed into place by close()), else `path` itself (a run that closed cleanly, e.g. after
  // SIGTERM), which is then appended to in place. Besides the columns, fields written after the
  // checkpoint (attribute `sample` > samples) and the summary are removed. Errors if a column holds
  // fewer than `samples` rows (the file does not belong to that checkpoint).
  static Series reopen(MPI_Comm comm, const std::string& path, std::uint64_t samples);
  // The same, and records the restart's configuration: /provenance and /config are rewritten from
  // `config` (a restart may change restartable parameters such as the run length), /provenance keeps
  // `restarts` (count) and `restart_history` (one line per restart: date, samples kept, command line).
  static Series reopen(MPI_Comm comm, const std::string& path, std::uint64_t samples, const std::string& model,
                       const core::Config& config);

  // Appends one sample: column name -> value; rank 0's values are stored. Collective; every rank must
  // pass the same column names in the same order (checked). A column missing from a row gets NaN; a
  // column first seen after some samples is back-filled with NaN, so all columns keep equal lengths.
  void append(const std::vector<std::pair<std::string, double>>& row);
  std::uint64_t samples() const { return m_samples; }
  const std::vector<std::string>& columns() const { return m_columns; }  // in first-seen order

  // A distributed field (rows split across ranks, see H5File::write_rows) stored as
  // /fields/<name>/<index, 9 digits>, with attribute `sample` = samples() at the time of writing (used
  // by reopen). An existing field of that name and index is overwritten. Every kFieldsPerOpen fields
  // the file is closed and reopened (releases HDF5's per-dataset memory). Returns the dataset path, for
  // the caller's own attributes (time, cycle).
  std::string write_field(const std::string& name, std::uint64_t index, std::span<const double> local_rows,
                          const std::vector<std::uint64_t>& global_shape, std::uint64_t first_row);

  // Scalars and arrays of the final summary (/summary attributes and datasets); rank 0's values are
  // stored (a line with rank-local wall times is fine). Collective.
  void summary(const std::string& name, double value);
  void summary(const std::string& name, const std::string& text);  // e.g. the one-line summary "line"
  void summary_array(const std::string& name, std::span<const double> values);

  H5File& file() { return m_file; }
  // H5File::with_file_closed for the results file (e.g. PetscViewerHDF5 writing a Vec into it); use
  // this rather than file().with_file_closed(), which refuses while the series columns are open.
  void with_file_closed(const std::function<void(const std::string& path)>& fn);
  // Makes the file on disk consistent up to here (call right after writing a checkpoint, so that a
  // job killed later still leaves a results file the restart can reopen).
  void flush() { m_file.flush(); }
  // Closes, and if the file was written under "<path>.tmp" renames it into place. Without close()
  // (an exception, a crash) the temporary file stays and `path` is untouched.
  void close();
  const std::string& path() const { return m_final_path; }

 private:
  Series(H5File f, std::string final_path, std::string tmp_path, std::uint64_t samples);
  H5File m_file;
  std::string m_final_path;
  std::string m_tmp_path;  // file being written if it is not m_final_path ("" = written in place)
  std::uint64_t m_samples = 0;
  // write_field closes and reopens the file after this many fields (HDF5 holds every new dataset's
  // object header until the file is closed); no open object may span a write_field call.
  static constexpr int kFieldsPerOpen = 64;
  int m_fields_since_open = 0;
  std::vector<std::string> m_columns;
  std::vector<detail::Hid> m_column_ids;  // open /series datasets, parallel to m_columns (closed first)

 public:
  Series(Series&&) noexcept = default;
  Series& operator=(Series&& o) noexcept;  // closes this file's datasets before its file
};

}  // namespace io
