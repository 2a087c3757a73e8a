// Parameter declarations, parsing, validation and the scene's derived values.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>

#include "core/error.hpp"
#include "core/parameters.hpp"
#include "core/rng.hpp"
#include "core/run_control.hpp"
#include "core/scene.hpp"

using core::Config;
using core::Error;
using core::ParamTable;
using core::Range;

namespace {

ParamTable demo_table() {
  ParamTable t("demo", "demo_");
  t.real("x", 1.5, "sigma", "a length", Range::positive(10))
      .integer("n", 3, "1", "a count", Range::closed(1, 100))
      .boolean("flag", false, "a switch")
      .choice("kind", "a", {"a", "b"}, "a choice")
      .real("steps", 10, "1", "run length", Range::nonnegative())
      .restartable();
  return t;
}

Config defaults(const ParamTable& t) {
  Config c;
  for (const auto& s : t.specs()) c.add(core::parse_value(s, s.default_value, false));
  return c;
}

}  // namespace

TEST(Parameters, DefaultsAndTypedAccess) {
  const auto t = demo_table();
  Config c = defaults(t);
  EXPECT_DOUBLE_EQ(c.real("demo_x"), 1.5);
  EXPECT_EQ(c.integer("demo_n"), 3);
  EXPECT_FALSE(c.boolean("demo_flag"));
  EXPECT_EQ(c.text("demo_kind"), "a");
  EXPECT_FALSE(c.was_set("demo_x"));
  c.set("demo_x", "2*pi");
  EXPECT_DOUBLE_EQ(c.real("demo_x"), 2 * M_PI);
  EXPECT_TRUE(c.was_set("demo_x"));
  c.set("demo_flag", "");  // "-demo_flag" alone means true
  EXPECT_TRUE(c.boolean("demo_flag"));
}

TEST(Parameters, BadValuesNameTheOption) {
  const auto t = demo_table();
  Config c = defaults(t);
  auto message = [&](const char* name, const char* value) {
    try {
      c.set(name, value);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("demo_x", "0").find("-demo_x"), std::string::npos);  // range (0, 10]
  EXPECT_NE(message("demo_x", "0").find("(0, 10]"), std::string::npos);
  EXPECT_NE(message("demo_x", "abc").find("real number"), std::string::npos);  // type
  EXPECT_NE(message("demo_n", "2.5").find("integer"), std::string::npos);
  EXPECT_NE(message("demo_n", "101").find("[1, 100]"), std::string::npos);
  EXPECT_NE(message("demo_kind", "c").find("{a, b}"), std::string::npos);
  EXPECT_NE(message("demo_flag", "maybe").find("-demo_flag"), std::string::npos);
  EXPECT_NE(message("demo_x", "nan").find("-demo_x"), std::string::npos);
}

TEST(Parameters, RestartConflictsIgnoreRestartableOnes) {
  const auto t = demo_table();
  Config a = defaults(t), b = defaults(t);
  b.set("demo_steps", "20");
  EXPECT_TRUE(a.restart_conflicts(b).empty());
  b.set("demo_x", "2");
  ASSERT_EQ(a.restart_conflicts(b).size(), 1u);
  EXPECT_NE(a.restart_conflicts(b)[0].find("-demo_x"), std::string::npos);
}

TEST(Parameters, YamlLinesCarryUnitsAndMeaning) {
  const auto t = demo_table();
  const std::string y = defaults(t).to_yaml();
  EXPECT_NE(y.find("demo_x: 1.5  # [sigma] a length (default)"), std::string::npos);
  EXPECT_NE(y.find("demo_kind: \"a\""), std::string::npos);
}

TEST(Parameters, ReadFromOptionsDatabaseAndRejectUnknown) {
  const auto t = demo_table();
  PetscOptionsSetValue(nullptr, "-demo_x", "4");
  PetscOptionsSetValue(nullptr, "-demo_typo", "1");
  PetscOptionsSetValue(nullptr, "-md_cell_size", "1.1");
  const ParamTable* tables[] = {&t};
  Config c = core::read_config(PETSC_COMM_WORLD, tables);
  EXPECT_DOUBLE_EQ(c.real("demo_x"), 4);
  EXPECT_TRUE(c.was_set("demo_x"));
  const std::vector<std::string> foreign = {"md_"};
  try {
    core::reject_unknown_options(foreign);
    FAIL() << "unknown option accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-demo_typo"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find("-md_cell_size"), std::string::npos);
  }
  PetscOptionsClearValue(nullptr, "-demo_typo");
  auto skipped = core::reject_unknown_options(foreign);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0], "-md_cell_size");
  PetscOptionsClearValue(nullptr, "-md_cell_size");
  PetscOptionsSetValue(nullptr, "-demo_n", "0");
  EXPECT_THROW(core::read_config(PETSC_COMM_WORLD, tables), Error);
  PetscOptionsClearValue(nullptr, "-demo_n");
  PetscOptionsClearValue(nullptr, "-demo_x");
}

TEST(Scene, DerivedValuesMatchPhysicsTable) {
  Config c;
  for (const auto& s : core::scene_table().specs()) c.add(core::parse_value(s, s.default_value, false));
  auto scene = core::Scene::from_config(c);
  // physics.md §1: H = 5.4 sigma at 6/sigma^2; f* = 0.4174 -> period sqrt(H)/f* = 5.5673; Gamma = 2.2 ->
  // A = 1.7272 sigma. The table is quoted to 4-5 digits, hence the tolerances.
  EXPECT_NEAR(scene.depth, 5.4, 1e-12);
  EXPECT_NEAR(scene.period, 5.5673, 5e-5);
  EXPECT_NEAR(scene.amplitude, 1.7272, 5e-5);
  EXPECT_EQ(scene.particles, 10584);
  EXPECT_EQ(scene.bins_x, 42);
  // Plate starts at mid height moving up: z_p(0) = A, v_p(0) = A omega > 0.
  EXPECT_DOUBLE_EQ(scene.plate_z(0), scene.amplitude);
  EXPECT_NEAR(scene.plate_v(0), 1.949, 5e-4);
  EXPECT_NEAR(scene.plate_z(scene.period / 4), 2 * scene.amplitude, 1e-12);
  c.set("gamma", "1.955");
  EXPECT_NEAR(core::Scene::from_config(c).amplitude, 1.5349, 5e-5);
  c.set("bin_size", "4");  // 42/4 is not whole
  EXPECT_THROW(core::Scene::from_config(c), Error);
}

TEST(Philox, DeterministicAndStandardNormal) {
  core::Philox a(7, core::Stream::pattern_test), b(7, core::Stream::pattern_test), c(8, core::Stream::pattern_test);
  EXPECT_EQ(a.bits(3, 4), b.bits(3, 4));
  EXPECT_NE(a.bits(3, 4), c.bits(3, 4));
  EXPECT_NE(a.bits(3, 4), a.bits(4, 3));
  // Moments of 4e5 normals: mean 0 and variance 1 within ~5 standard errors (se(mean) = 1.6e-3,
  // se(var) = sqrt(2/n) = 2.2e-3), kurtosis 3 within 5 se (sqrt(96/n) = 0.015).
  double s1 = 0, s2 = 0, s4 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i)
    for (double z : a.normals(i, 0)) {
      s1 += z;
      s2 += z * z;
      s4 += z * z * z * z;
    }
  const double m = 4.0 * n;
  EXPECT_NEAR(s1 / m, 0.0, 8e-3);
  EXPECT_NEAR(s2 / m, 1.0, 1.1e-2);
  EXPECT_NEAR((s4 / m) / ((s2 / m) * (s2 / m)), 3.0, 0.08);
}

TEST(RunControl, RestartKeepsOrDropsTheAveragingWindow) {
  // Checkpoint after 220 cycles of a 120 + 100 run: the window holds the last 100.
  EXPECT_FALSE(core::restart_discards_window(220, 100, 120, "transient_cycles"));  // same transient: keep
  EXPECT_TRUE(core::restart_discards_window(220, 100, 400, "transient_cycles"));   // ends later: drop
  EXPECT_TRUE(core::restart_discards_window(220, 100, 220, "transient_cycles"));   // ends at the checkpoint
  EXPECT_FALSE(core::restart_discards_window(50, 0, 120, "transient_cycles"));     // nothing averaged yet
  // A transient ending inside the window (or before it) needs samples the checkpoint does not hold.
  for (long long t : {150LL, 100LL, 0LL}) {
    try {
      core::restart_discards_window(220, 100, t, "transient_cycles");
      ADD_FAILURE() << "no error for transient " << t;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find("-transient_cycles"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(core::restart_discards_window(50, 0, 10, "transient_cycles"), core::Error);  // 40 wanted, 0 held
}
