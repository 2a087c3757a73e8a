// io::write_provenance and io::Series on 1 and 2 ranks: provenance and typed configuration read back,
// the temporary-name/rename life cycle, NaN back-fill, fields, summary, and a restart (reopen +
// truncate) that reproduces the unbroken run's file content bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/version.hpp"
#include "io/provenance.hpp"
#include "io/series.hpp"
#include "io_test_util.hpp"
#include "support/mpi_test.hpp"

namespace fs = std::filesystem;
using testsupport::all_ranks;
using testsupport::rank;
using testsupport::size;

TEST(Provenance, WrittenAndReadBack) {
  const std::string path = testsupport::scratch_dir("prov") + "/p.h5";
  core::Config cfg = iotest::test_config();
  cfg.set("iot_gamma", "2.35");
  cfg.set("iot_wet", "yes");
  cfg.set("iot_label", "with \"quotes\" and # hash");
  {
    auto f = io::H5File::create(MPI_COMM_WORLD, path);
    io::write_provenance(f, "testmodel", cfg);
  }
  auto f = io::H5File::open(MPI_COMM_WORLD, path, io::Mode::read);
  EXPECT_EQ(f.attr_string("/provenance", "model"), "testmodel");
  EXPECT_EQ(f.attr_string("/provenance", "code_version"), core::code_version());
  EXPECT_EQ(f.attr_int("/provenance", "ranks"), size());
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(f.attr_string("/provenance", "host"), host);
  const std::string date = f.attr_string("/provenance", "date_utc");
  EXPECT_EQ(date.size(), 20u);
  EXPECT_EQ(date.back(), 'Z');
  // Not set explicitly: taken from /proc, so it names this test executable.
  EXPECT_NE(f.attr_string("/provenance", "command_line").find("test_io"), std::string::npos);
  EXPECT_EQ(io::read_config_yaml(f), cfg.to_yaml());
  // Typed /config attributes.
  EXPECT_EQ(f.attr_double("/config", "iot_gamma"), 2.35);
  EXPECT_EQ(f.attr_int("/config", "iot_nx"), 16);
  EXPECT_EQ(f.attr_int("/config", "iot_steps"), 100);
  EXPECT_EQ(f.attr_string("/config", "iot_label"), "with \"quotes\" and # hash");
  EXPECT_EQ(f.attr_string("/config", "iot_scheme"), "rk2");
  EXPECT_EQ(f.attr_double("/config", "iot_tiny"), 1e-300);
  // Read back as a Config: identical values, no restart conflicts in either direction.
  core::Config back = io::read_config(f, cfg);
  ASSERT_EQ(back.entries().size(), cfg.entries().size());
  for (std::size_t i = 0; i < cfg.entries().size(); ++i)
    EXPECT_EQ(back.entries()[i].value, cfg.entries()[i].value) << cfg.entries()[i].spec.name;
  EXPECT_TRUE(back.boolean("iot_wet"));
  EXPECT_TRUE(cfg.restart_conflicts(back).empty());
  EXPECT_TRUE(back.restart_conflicts(cfg).empty());
}

TEST(Provenance, CommandLineAsSet) {
  const std::string path = testsupport::scratch_dir("prov_cmd") + "/p.h5";
  const char* args[] = {"shaker_md", "-options_file_yaml", "scenes/a b.yaml", "-md_x", "it's"};
  io::set_command_line(5, const_cast<char**>(args));
  auto f = io::H5File::create(MPI_COMM_WORLD, path);
  io::write_provenance(f, "m", iotest::test_config());
  EXPECT_EQ(f.attr_string("/provenance", "command_line"),
            "shaker_md -options_file_yaml 'scenes/a b.yaml' -md_x 'it'\\''s'");
  io::set_command_line(0, nullptr);  // back to /proc for the other tests
}

namespace {

// One sample's columns: every bit of each value depends on the sample index.
std::vector<std::pair<std::string, double>> row_of(std::uint64_t s, double offset = 0) {
  return {{"cycle", static_cast<double>(s)},
          {"time", 0.1 * static_cast<double>(s) + offset},
          {"psi2", iotest::test_double(s) + offset}};
}

// A 2-D field [5, 4] split unevenly over the ranks.
void write_field(io::Series& s, std::uint64_t index, double offset) {
  std::uint64_t first = 0, count = 0;
  iotest::split_rows(5, size(), rank(), index % 2 == 1, first, count);
  std::vector<double> v(count * 4);
  for (std::uint64_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(index * 100 + first * 4 + i) + offset;
  const std::string p = s.write_field("zcm", index, v, {5, 4}, first);
  s.file().set_attr(p, "cycle", static_cast<long long>(index));
}

// The run: samples [from, to), a field every other sample; `offset` != 0 marks values that a restart
// must discard.
void run(io::Series& s, std::uint64_t from, std::uint64_t to, double offset = 0) {
  for (std::uint64_t k = from; k < to; ++k) {
    s.append(row_of(k, offset));
    if (k % 2 == 0) write_field(s, k, offset);
  }
}

void finish(io::Series& s) {
  s.summary("psi2_mean", 0.5);
  s.summary("line", std::string("done"));
  const std::vector<double> spec{1, 2, 3};
  s.summary_array("spectrum", spec);
  s.close();
}

// Everything a restart must reproduce: the columns and the fields with their attributes, bit for bit.
bool same_content(const std::string& a, const std::string& b) {
  auto fa = io::H5File::open(MPI_COMM_WORLD, a, io::Mode::read);
  auto fb = io::H5File::open(MPI_COMM_WORLD, b, io::Mode::read);
  bool ok = fa.list("/series") == fb.list("/series") && fa.list("/fields/zcm") == fb.list("/fields/zcm");
  if (!ok) return false;
  for (const auto& c : fa.list("/series"))
    ok = ok && iotest::bits_equal(fa.read_all<double>("/series/" + c), fb.read_all<double>("/series/" + c));
  for (const auto& i : fa.list("/fields/zcm")) {
    const std::string p = "/fields/zcm/" + i;
    ok = ok && iotest::bits_equal(fa.read_all<double>(p), fb.read_all<double>(p)) &&
         fa.attr_int(p, "cycle") == fb.attr_int(p, "cycle") && fa.attr_int(p, "sample") == fb.attr_int(p, "sample");
  }
  ok = ok && fa.attr_string("/series", "columns") == fb.attr_string("/series", "columns");
  ok = ok && fa.attr_double("/summary", "psi2_mean") == fb.attr_double("/summary", "psi2_mean");
  return ok;
}

}  // namespace

TEST(Series, CreateWritesTemporaryAndCloseRenames) {
  const std::string dir = testsupport::scratch_dir("series_rename");
  const std::string path = dir + "/run.h5";
  auto s = io::Series::create(MPI_COMM_WORLD, path, "testmodel", iotest::test_config());
  EXPECT_TRUE(fs::exists(path + ".tmp"));
  EXPECT_FALSE(fs::exists(path));
  run(s, 0, 4);
  EXPECT_EQ(s.samples(), 4u);
  finish(s);
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_TRUE(all_ranks(fs::exists(path) && !fs::exists(path + ".tmp")));
  auto f = io::H5File::open(MPI_COMM_WORLD, path, io::Mode::read);
  EXPECT_EQ(f.attr_string("/provenance", "model"), "testmodel");
  EXPECT_EQ(f.attr_string("/series", "columns"), "cycle,time,psi2");
  EXPECT_EQ(f.read_all<double>("/series/cycle"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(f.list("/fields/zcm"), (std::vector<std::string>{"000000000", "000000002"}));
  EXPECT_EQ(f.shape("/fields/zcm/000000002"), (std::vector<std::uint64_t>{5, 4}));
  EXPECT_EQ(f.read_all<double>("/fields/zcm/000000002")[19], 219.0);
  EXPECT_EQ(f.attr_int("/fields/zcm/000000002", "sample"), 3);  // written after sample 2 was appended
  EXPECT_EQ(f.attr_string("/summary", "line"), "done");
  EXPECT_EQ(f.read_all<double>("/summary/spectrum"), (std::vector<double>{1, 2, 3}));
}

// A run that fails (no close) leaves its temporary file and does not touch an existing good file.
TEST(Series, FailedRunLeavesGoodFileUntouched) {
  const std::string dir = testsupport::scratch_dir("series_fail");
  const std::string path = dir + "/run.h5";
  {
    auto s = io::Series::create(MPI_COMM_WORLD, path, "m", iotest::test_config());
    run(s, 0, 3);
    finish(s);
  }
  {
    auto s = io::Series::create(MPI_COMM_WORLD, path, "m", iotest::test_config());
    run(s, 0, 7);
    // destroyed without close(), as by an exception
  }
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_TRUE(all_ranks(fs::exists(path + ".tmp")));
  auto f = io::H5File::open(MPI_COMM_WORLD, path, io::Mode::read);
  EXPECT_EQ(f.shape("/series/time"), std::vector<std::uint64_t>{3});
}

TEST(Series, NewAndMissingColumnsAreNaN) {
  const std::string path = testsupport::scratch_dir("series_nan") + "/run.h5";
  auto s = io::Series::create(MPI_COMM_WORLD, path, "m", iotest::test_config());
  s.append({{"a", 1.0}});
  s.append({{"a", 2.0}});
  s.append({{"b", 30.0}, {"a", 3.0}});  // b is new: back-filled
  s.append({{"b", 40.0}});              // a missing: NaN
  EXPECT_EQ(s.columns(), (std::vector<std::string>{"a", "b"}));
  auto a = s.file().read_all<double>("/series/a");
  auto b = s.file().read_all<double>("/series/b");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(a[2], 3.0);
  EXPECT_TRUE(std::isnan(a[3]));
  EXPECT_TRUE(std::isnan(b[0]) && std::isnan(b[1]));
  EXPECT_EQ(b[3], 40.0);
  EXPECT_THROW(s.append({{"bad/name", 1.0}}), core::Error);
  // Summary values may differ between ranks (wall times): rank 0's are stored.
  s.summary("wall", 10.0 + rank());
  s.summary("line", "took " + std::to_string(rank()) + " s");
  EXPECT_EQ(s.file().attr_double("/summary", "wall"), 10.0);
  EXPECT_EQ(s.file().attr_string("/summary", "line"), "took 0 s");
  // Different column names on different ranks: caught before any collective write.
  if (size() > 1) {
    try {
      s.append({{rank() == 0 ? "a" : "b", 1.0}});
      ADD_FAILURE() << "no error";
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find("different column names"), std::string::npos);
    }
  }
  s.close();
}

// Unbroken: samples 0..9. Restarted: 0..4, checkpoint at 5 samples, then samples 5..7 with other
// values that the restart must discard, a hard stop (no close: the .tmp stays), reopen at 5, 5..9.
TEST(Series, RestartReproducesTheUnbrokenRun) {
  const std::string dir = testsupport::scratch_dir("series_restart");
  const core::Config cfg = iotest::test_config();
  {
    auto s = io::Series::create(MPI_COMM_WORLD, dir + "/unbroken.h5", "m", cfg);
    run(s, 0, 10);
    finish(s);
  }
  {
    auto s = io::Series::create(MPI_COMM_WORLD, dir + "/chain.h5", "m", cfg);
    run(s, 0, 5);
    s.flush();  // the checkpoint at 5 samples
    run(s, 5, 8, 0.125);
  }
  {
    auto s = io::Series::reopen(MPI_COMM_WORLD, dir + "/chain.h5", 5);
    EXPECT_EQ(s.samples(), 5u);
    EXPECT_EQ(s.columns(), (std::vector<std::string>{"cycle", "time", "psi2"}));
    EXPECT_EQ(s.file().list("/fields/zcm"), (std::vector<std::string>{"000000000", "000000002", "000000004"}));
    run(s, 5, 10);
    finish(s);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_TRUE(all_ranks(!fs::exists(dir + "/chain.h5.tmp")));
  EXPECT_TRUE(all_ranks(same_content(dir + "/unbroken.h5", dir + "/chain.h5")));

  // A second restart of the finished (renamed) file, with a changed restartable parameter: the file
  // is reopened in place, its summary dropped, the restart recorded in /provenance.
  core::Config longer = cfg;
  longer.set("iot_steps", "200");
  {
    auto s = io::Series::reopen(MPI_COMM_WORLD, dir + "/chain.h5", 8, "m", longer);
    EXPECT_FALSE(s.file().exists("/summary"));
    EXPECT_EQ(s.file().attr_int("/provenance", "restarts"), 1);
    EXPECT_EQ(s.file().attr_int("/config", "iot_steps"), 200);
    EXPECT_NE(s.file().attr_string("/provenance", "restart_history").find("samples=8"), std::string::npos);
    run(s, 8, 10);
    finish(s);
  }
  EXPECT_TRUE(all_ranks(same_content(dir + "/unbroken.h5", dir + "/chain.h5")));
}

TEST(Series, ReopenRejectsAFileShorterThanTheCheckpoint) {
  const std::string dir = testsupport::scratch_dir("series_short");
  {
    auto s = io::Series::create(MPI_COMM_WORLD, dir + "/r.h5", "m", iotest::test_config());
    run(s, 0, 3);
    s.close();
  }
  try {
    auto s = io::Series::reopen(MPI_COMM_WORLD, dir + "/r.h5", 4);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds 3 samples"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::Series::reopen(MPI_COMM_WORLD, dir + "/absent.h5", 0), core::Error);
}

// The results file can be closed around foreign writers (PetscViewerHDF5) while the series is open.
TEST(Series, WithFileClosedKeepsAppending) {
  const std::string path = testsupport::scratch_dir("series_closed") + "/run.h5";
  auto s = io::Series::create(MPI_COMM_WORLD, path, "m", iotest::test_config());
  run(s, 0, 3);
  EXPECT_THROW(s.file().with_file_closed([](const std::string&) {}), core::Error);  // columns open
  s.with_file_closed([](const std::string& p) {
    auto other = io::H5File::open(MPI_COMM_WORLD, p, io::Mode::read_write);
    other.write_all<double>("/fields/foreign", std::vector<double>{7, 8}, {2});
  });
  run(s, 3, 6);
  EXPECT_EQ(s.file().read_all<double>("/fields/foreign"), (std::vector<double>{7, 8}));
  EXPECT_EQ(s.file().read_all<double>("/series/cycle"), (std::vector<double>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(s.file().is_group("/fields/zcm"));
  EXPECT_FALSE(s.file().is_group("/fields/foreign"));
  s.close();
  // A restart leaves the foreign dataset alone and still truncates.
  auto r = io::Series::reopen(MPI_COMM_WORLD, path, 2);
  EXPECT_EQ(r.file().read_all<double>("/fields/foreign"), (std::vector<double>{7, 8}));
  EXPECT_EQ(r.file().list("/fields/zcm"), (std::vector<std::string>{"000000000"}));
  r.close();
}

// Regression: HDF5 keeps the object header of every dataset created since the file was opened (~7 KB
// per field of this size), so a run writing a field per cycle grew by ~18 KB per cycle (MD 42^2: 13.7
// -> 22.5 MB private over 500 cycles). Series reopens the file every kFieldsPerOpen fields. Without
// that, the 1000 fields after the first 200 add ~7 MB here; with it, ~0.1 MB (measured 60 B per field:
// the group's links). Bound 1.5 MB: 5x the fixed growth, under a quarter of the leak.
TEST(Series, ManyFieldsDoNotGrowMemory) {
  const std::string path = testsupport::scratch_dir("series_mem") + "/run.h5";
  auto s = io::Series::create(MPI_COMM_WORLD, path, "m", iotest::test_config());
  double before = 0;
  for (std::uint64_t k = 0; k < 1200; ++k) {
    s.append(row_of(k));
    write_field(s, k, 0);
    if (k == 199) before = core::memory_usage().private_resident;
  }
  const double growth = core::memory_usage().private_resident - before;
  EXPECT_LT(growth, 1.5e6) << "private memory grew by " << growth << " B over 1000 fields";
  EXPECT_EQ(s.file().list("/fields/zcm").size(), 1200u);
  EXPECT_EQ(s.file().read_all<double>("/fields/zcm/000001199")[0], 119900.0);
  s.close();
}
