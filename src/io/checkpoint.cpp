#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/error.hpp"
#include "core/run_control.hpp"
#include "io/provenance.hpp"

namespace io {

namespace fs = std::filesystem;

namespace {

int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

std::string bcast_string(MPI_Comm comm, std::string s) {
  long long n = static_cast<long long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, comm);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
  return s;
}

// Rank 0 ran `what`; every rank throws its error message (if any) as a collective core::Error.
void agree_on_error(MPI_Comm comm, const std::string& rank0_error) {
  const std::string e = bcast_string(comm, rank0_error);
  if (!e.empty()) throw core::Error(e);
}

// The counter of "<model>-<digits>.h5", or -1 for any other name (temporary files included).
long long counter_of(const std::string& name, const std::string& model) {
  const std::string pre = model + "-", post = ".h5";
  if (name.size() <= pre.size() + post.size() || name.compare(0, pre.size(), pre) != 0 ||
      name.compare(name.size() - post.size(), post.size(), post) != 0)
    return -1;
  const std::string digits = name.substr(pre.size(), name.size() - pre.size() - post.size());
  if (digits.empty() || digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoll(digits);
}

// Every checkpoint of `model` in `dir` (rank-local view of the file system), by counter.
std::vector<std::pair<long long, std::string>> list_checkpoints(const std::string& dir, const std::string& model) {
  std::vector<std::pair<long long, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const long long c = counter_of(e.path().filename().string(), model);
    if (c >= 0) out.emplace_back(c, e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Data and name on stable storage before the rename is relied on (a crash right after the rename must
// not leave an empty file under the final name).
void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

Checkpointer::Checkpointer(MPI_Comm comm, std::string dir, std::string model, int keep)
    : m_comm(comm), m_dir(std::move(dir)), m_model(std::move(model)), m_keep(keep) {
  if (keep < 0) throw core::Error("checkpoint keep count must be >= 0 (0 keeps all), got " + std::to_string(keep));
  if (m_model.empty() || m_model.find('/') != std::string::npos)
    throw core::Error("invalid checkpoint model name '" + m_model + "'");
  if (m_dir.empty()) m_dir.push_back('.');  // (not = ".": GCC 12 warns falsely, -Wrestrict, PR 105329)
}

std::string Checkpointer::path_for(long long counter) const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%09lld", counter);
  return (fs::path(m_dir) / (m_model + "-" + buf + ".h5")).string();
}

CheckpointInfo Checkpointer::write(long long counter, const core::Config& config,
                                   const std::function<void(H5File&)>& fill) {
  if (counter < 0) throw core::Error("checkpoint counter must be >= 0, got " + std::to_string(counter));
  const std::string final_path = path_for(counter);
  const std::string tmp = final_path + ".tmp";
  const bool root = rank_of(m_comm) == 0;
  core::create_output_dir(m_comm, m_dir, "checkpoint directory");

  H5File f = H5File::create(m_comm, tmp);
  try {
    write_provenance(f, m_model, config);
    f.create_group("/checkpoint");
    f.set_attr("/checkpoint", "model", m_model);
    f.set_attr("/checkpoint", "counter", counter);
    fill(f);
    f.set_attr("/checkpoint", "complete", 1LL);
    f.close();
  } catch (const core::Error& e) {
    if (e.collective()) {
      try {
        f.close();
      } catch (...) {
      }
      MPI_Barrier(m_comm);
    }
    if (root) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
    throw;
  } catch (...) {
    if (root) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
    throw;
  }

  MPI_Barrier(m_comm);  // every rank has closed the file
  std::string err;
  if (root) {
    fsync_path(tmp, false);
    std::error_code ec;
    fs::rename(tmp, final_path, ec);
    if (ec) {
      err = "cannot rename checkpoint " + tmp + " to " + final_path + ": " + ec.message();
    } else {
      fsync_path(m_dir, true);
      // Retention: the newest `keep` at or below this counter; nothing above it.
      auto all = list_checkpoints(m_dir, m_model);
      int kept = 0;
      for (auto it = all.rbegin(); it != all.rend(); ++it) {
        bool drop = it->first > counter;
        if (!drop && it->first <= counter) drop = m_keep > 0 && ++kept > m_keep;
        if (drop) fs::remove(it->second, ec);
      }
    }
  }
  agree_on_error(m_comm, err);
  return CheckpointInfo{final_path, counter};
}

std::optional<CheckpointInfo> Checkpointer::latest() const {
  long long counter = -1;
  std::string path;
  if (rank_of(m_comm) == 0) {
    auto all = list_checkpoints(m_dir, m_model);
    if (!all.empty()) std::tie(counter, path) = all.back();
  }
  MPI_Bcast(&counter, 1, MPI_LONG_LONG, 0, m_comm);
  path = bcast_string(m_comm, path);
  if (counter < 0) return std::nullopt;
  return CheckpointInfo{path, counter};
}

CheckpointInfo Checkpointer::resolve(const std::string& restart) const {
  if (restart == "latest") {
    auto l = latest();
    if (!l)
      throw core::Error("-restart latest: no checkpoint " + m_model + "-<counter>.h5 in " + m_dir +
                        " (temporary *.tmp files are incomplete and ignored)");
    return *l;
  }
  if (restart.empty()) throw core::Error("-restart: empty value (give 'latest' or a checkpoint file)");
  int there = 0;
  if (rank_of(m_comm) == 0) {
    std::error_code ec;
    there = fs::is_regular_file(restart, ec) ? 1 : 0;
  }
  MPI_Bcast(&there, 1, MPI_INT, 0, m_comm);
  if (!there) throw core::Error("-restart " + restart + ": no such checkpoint file");
  H5File f = H5File::open(m_comm, restart, Mode::read);
  if (!f.exists("/checkpoint") || !f.has_attr("/checkpoint", "counter"))
    throw core::Error("-restart " + restart + ": not a checkpoint (no /checkpoint@counter)");
  return CheckpointInfo{restart, f.attr_int("/checkpoint", "counter")};
}

namespace {

// The checks every reader of a checkpoint makes: complete, and written by `model`.
void check_model_checkpoint(const H5File& f, const std::string& model, const std::string& where) {
  if (!f.exists("/checkpoint") || !f.has_attr("/checkpoint", "complete") || f.attr_int("/checkpoint", "complete") != 1)
    throw core::Error(where + " is not a complete checkpoint");
  const std::string stored_model = f.attr_string("/checkpoint", "model");
  if (stored_model != model)
    throw core::Error(where + " was written by model '" + stored_model + "', not '" + model + "'");
}

}  // namespace

H5File open_model_checkpoint(MPI_Comm comm, const std::string& path, const std::string& model,
                             const std::string& where) {
  int there = 0;
  if (rank_of(comm) == 0) {
    std::error_code ec;
    there = fs::is_regular_file(path, ec) ? 1 : 0;
  }
  MPI_Bcast(&there, 1, MPI_INT, 0, comm);
  if (!there) throw core::Error(where + ": no such file");
  H5File f = H5File::open(comm, path, Mode::read);
  check_model_checkpoint(f, model, where);
  return f;
}

H5File open_checkpoint(MPI_Comm comm, const CheckpointInfo& info, const std::string& model,
                       const core::Config& config) {
  H5File f = H5File::open(comm, info.path, Mode::read);
  const std::string where = "checkpoint " + info.path;
  check_model_checkpoint(f, model, where);
  const long long counter = f.attr_int("/checkpoint", "counter");
  if (counter != info.counter)
    throw core::Error(where + " holds counter " + std::to_string(counter) + ", expected " +
                      std::to_string(info.counter));

  const core::Config stored = read_config(f, config);
  std::vector<std::string> conflicts = config.restart_conflicts(stored);
  for (const auto& e : config.entries())
    if (!e.spec.restart_may_change && !stored.has(e.spec.name) &&
        e.value != core::parse_value(e.spec, e.spec.default_value, false).value)
      conflicts.push_back("-" + e.spec.name + " (absent, i.e. default " + e.spec.default_value + ", vs " + e.value +
                          ")");
  if (!conflicts.empty()) {
    std::string list;
    for (const auto& c : conflicts) list += "\n  " + c;
    throw core::Error(where +
                      " was written with a different configuration in parameters that a restart may not "
                      "change (checkpoint vs current):" +
                      list);
  }
  return f;
}

}  // namespace io
