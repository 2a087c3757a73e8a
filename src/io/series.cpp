#include "io/series.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "io/h5detail.hpp"
#include "io/provenance.hpp"

namespace io {

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

// Rank 0 looks at the file system, every rank gets its answer.
bool exists_on_rank0(MPI_Comm comm, const std::string& path) {
  int there = 0;
  if (rank_of(comm) == 0) {
    std::error_code ec;
    there = std::filesystem::exists(path, ec) ? 1 : 0;
  }
  MPI_Bcast(&there, 1, MPI_INT, 0, comm);
  return there != 0;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size() && !s.empty()) {
    const std::size_t b = s.find(',', a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

// Grows a 1-D extendible dataset to `n` values; the new ones are NaN (the fill value set below).
void extend_to(H5File& f, const std::string& dataset, std::uint64_t n) {
  detail::Hid ds = detail::open_dataset(f.id(), f.path(), dataset);
  const hsize_t len = n;
  detail::check(H5Dset_extent(ds, &len), "cannot extend", f.path(), dataset);
}

// A new column: chunked, extendible, NaN where nothing was written.
void create_column(H5File& f, const std::string& dataset) {
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
  detail::Hid space(H5Screate_simple(1, &zero, &unlimited));
  detail::Hid dcpl(H5Pcreate(H5P_DATASET_CREATE));
  detail::check(H5Pset_chunk(dcpl, 1, &chunk), "H5Pset_chunk", f.path(), dataset);
  const double fill = nan_value;
  detail::check(H5Pset_fill_value(dcpl, H5T_NATIVE_DOUBLE, &fill), "H5Pset_fill_value", f.path(), dataset);
  detail::Hid ds(
      detail::check_id(H5Dcreate2(f.id(), dataset.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                       "cannot create column", f.path(), dataset));
}

std::string field_path(const std::string& name, std::uint64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%09llu", static_cast<unsigned long long>(index));
  return "/fields/" + name + "/" + buf;
}

}  // namespace

Series::Series(H5File f, std::string final_path, std::string tmp_path, std::uint64_t samples)
    : m_file(std::move(f)), m_final_path(std::move(final_path)), m_tmp_path(std::move(tmp_path)), m_samples(samples) {}

Series Series::create(MPI_Comm comm, const std::string& path, const std::string& model, const core::Config& config) {
  const std::string tmp = path + ".tmp";
  H5File f = H5File::create(comm, tmp);
  write_provenance(f, model, config);
  f.create_group("/series");
  f.set_attr("/series", "columns", std::string());
  f.create_group("/fields");
  return Series(std::move(f), path, tmp, 0);
}

Series Series::reopen(MPI_Comm comm, const std::string& path, std::uint64_t samples) {
  const std::string tmp = path + ".tmp";
  const bool use_tmp = exists_on_rank0(comm, tmp);
  if (!use_tmp && !exists_on_rank0(comm, path))
    throw core::Error("cannot reopen results file " + path + " for the restart: neither it nor " + tmp + " exists");
  H5File f = H5File::open(comm, use_tmp ? tmp : path, Mode::read_write);
  Series s(std::move(f), path, use_tmp ? tmp : std::string(), samples);
  H5File& h = s.m_file;
  if (!h.exists("/series")) throw core::Error(h.path() + " is not a results file (no /series)");

  // Columns: every one must hold at least the checkpoint's samples.
  std::vector<std::string> cols =
      h.has_attr("/series", "columns") ? split(h.attr_string("/series", "columns")) : std::vector<std::string>();
  for (const auto& c : h.list("/series"))
    if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
  for (const auto& c : cols) {
    const auto shape = h.shape("/series/" + c);
    const std::uint64_t len = shape.empty() ? 0 : shape[0];
    if (len < samples)
      throw core::Error("results file " + h.path() + " holds " + std::to_string(len) + " samples in column '" + c +
                        "', but the checkpoint has seen " + std::to_string(samples) +
                        ": the file does not belong to this checkpoint");
    h.truncate("/series/" + c, samples);
  }
  s.m_columns = cols;
  h.set_attr("/series", "columns", join(cols));

  // Fields written after the checkpoint, and the summary of a run that had already finished.
  if (h.exists("/fields"))
    for (const auto& name : h.list("/fields")) {
      if (!h.is_group("/fields/" + name)) continue;  // a dataset someone else put there
      for (const auto& idx : h.list("/fields/" + name)) {
        const std::string p = "/fields/" + name + "/" + idx;
        if (h.has_attr(p, "sample") && static_cast<std::uint64_t>(h.attr_int(p, "sample")) > samples) h.remove(p);
      }
    }
  else
    h.create_group("/fields");
  h.remove("/summary");
  return s;
}

Series Series::reopen(MPI_Comm comm, const std::string& path, std::uint64_t samples, const std::string& model,
                      const core::Config& config) {
  Series s = reopen(comm, path, samples);
  H5File& h = s.m_file;
  long long restarts = 0;
  std::string history;
  if (h.exists("/provenance")) {
    if (h.has_attr("/provenance", "restarts")) restarts = h.attr_int("/provenance", "restarts");
    if (h.has_attr("/provenance", "restart_history")) history = h.attr_string("/provenance", "restart_history");
  }
  h.remove("/config");
  write_provenance(h, model, config);
  const std::string line = h.attr_string("/provenance", "date_utc") + " samples=" + std::to_string(samples) + " " +
                           h.attr_string("/provenance", "command_line");
  h.set_attr("/provenance", "restarts", restarts + 1);
  h.set_attr("/provenance", "restart_history", history + line + "\n");
  return s;
}

void Series::append(const std::vector<std::pair<std::string, double>>& row) {
  MPI_Comm comm = m_file.comm();
  // Every rank must name the same columns in the same order, or the collective writes below would
  // pair different datasets: one Allreduce of a hash of the names.
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& [name, v] : row)
    for (char c : name + '\n') {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ull;
    }
  std::uint64_t in[2] = {h, ~h}, out[2];
  MPI_Allreduce(in, out, 2, MPI_UINT64_T, MPI_MAX, comm);
  if (out[0] != h || out[1] != ~h)
    throw core::Error("Series::append " + m_file.path() + ": ranks passed different column names");

  bool new_columns = false;
  for (const auto& [name, v] : row) {
    if (std::find(m_columns.begin(), m_columns.end(), name) != m_columns.end()) continue;
    if (name.empty() || name.find('/') != std::string::npos || name.find(',') != std::string::npos)
      throw core::Error("Series::append " + m_file.path() + ": invalid column name '" + name + "'");
    create_column(m_file, "/series/" + name);
    if (m_samples > 0) extend_to(m_file, "/series/" + name, m_samples);
    m_columns.push_back(name);
    new_columns = true;
  }
  if (new_columns) m_file.set_attr("/series", "columns", join(m_columns));
  // Datasets stay open between samples (opening 8 datasets per sample cost more than writing them).
  while (m_column_ids.size() < m_columns.size())
    m_column_ids.push_back(
        detail::open_dataset(m_file.id(), m_file.path(), "/series/" + m_columns[m_column_ids.size()]));
  for (std::size_t i = 0; i < m_columns.size(); ++i) {
    double v = nan_value;
    for (const auto& [name, value] : row)
      if (name == m_columns[i]) v = value;
    detail::append_value(m_column_ids[i], m_file.comm(), m_file.path(), "/series/" + m_columns[i], v);
  }
  ++m_samples;
}

std::string Series::write_field(const std::string& name, std::uint64_t index, std::span<const double> local_rows,
                                const std::vector<std::uint64_t>& global_shape, std::uint64_t first_row) {
  // HDF5 keeps the object header of every dataset created since the file was opened in memory (~7 KB
  // each; measured: 4000 fields grew a process by 23 MB, a cap on the metadata cache did not help):
  // closing and reopening the file now and then releases them (tests/io: Series.ManyFieldsDoNotGrowMemory).
  if (++m_fields_since_open > kFieldsPerOpen) {
    with_file_closed([](const std::string&) {});
    m_fields_since_open = 1;
  }
  const std::string p = field_path(name, index);
  if (m_file.exists(p) && m_file.shape(p) != global_shape) m_file.remove(p);
  m_file.write_rows<double>(p, local_rows, global_shape, first_row);
  m_file.set_attr(p, "sample", static_cast<long long>(m_samples));
  return p;
}

// Summary values are rank 0's, like the columns' (a summary line may carry rank-local wall times,
// and HDF5 attributes must be identical on every rank).
void Series::summary(const std::string& name, double value) {
  MPI_Bcast(&value, 1, MPI_DOUBLE, 0, m_file.comm());
  m_file.create_group("/summary");
  m_file.set_attr("/summary", name, value);
}

void Series::summary(const std::string& name, const std::string& text) {
  std::string t = text;
  long long n = static_cast<long long>(t.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, m_file.comm());
  t.resize(static_cast<std::size_t>(n));
  MPI_Bcast(t.data(), static_cast<int>(n), MPI_CHAR, 0, m_file.comm());
  m_file.create_group("/summary");
  m_file.set_attr("/summary", name, t);
}

void Series::summary_array(const std::string& name, std::span<const double> values) {
  m_file.create_group("/summary");
  const std::string p = "/summary/" + name;
  m_file.remove(p);
  m_file.write_all<double>(p, values, {values.size()});
}

Series& Series::operator=(Series&& o) noexcept {
  if (this != &o) {
    m_column_ids.clear();
    m_file = std::move(o.m_file);
    m_final_path = std::move(o.m_final_path);
    m_tmp_path = std::move(o.m_tmp_path);
    m_samples = o.m_samples;
    m_fields_since_open = o.m_fields_since_open;
    m_columns = std::move(o.m_columns);
    m_column_ids = std::move(o.m_column_ids);
  }
  return *this;
}

void Series::with_file_closed(const std::function<void(const std::string& path)>& fn) {
  m_column_ids.clear();  // reopened by the next append
  m_file.with_file_closed(fn);
}

void Series::close() {
  m_column_ids.clear();
  if (!m_file.is_open()) return;
  MPI_Comm comm = MPI_COMM_NULL;
  MPI_Comm_dup(m_file.comm(), &comm);
  m_file.close();
  int ok = 1;
  std::string why;
  if (!m_tmp_path.empty()) {
    MPI_Barrier(comm);  // every rank has closed before the file changes its name
    if (rank_of(comm) == 0) {
      std::error_code ec;
      std::filesystem::rename(m_tmp_path, m_final_path, ec);
      if (ec) {
        ok = 0;
        why = ec.message();
      }
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  }
  MPI_Comm_free(&comm);
  if (!ok) throw core::Error("cannot rename " + m_tmp_path + " to " + m_final_path + (why.empty() ? "" : ": " + why));
  m_tmp_path.clear();
}

}  // namespace io
