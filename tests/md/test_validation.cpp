// Long checks (ctest label validation, -DSHAKER_VALIDATION=ON): the hard-case sweep, the sensitivity
// of the resting-contact rules, and 10^8 events of a dense elastic gas (validation.md A10.1). MD_SWEEP_CYCLES shortens
// the sweep for a manual look, MD_SWEEP_GAMMAS and MD_SWEEP_FSTARS (space-separated values) select part of it,
// MD_V_REST and MD_TC override the resting rules of the sweep (for a manual look at their cost).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <vector>

#include "md/engine.hpp"
#include "md/initial_state.hpp"
#include "pattern/pattern.hpp"

namespace {

struct Layer {
  md::EngineConfig cfg;
  double T = 0;
  long long n = 0;
};

// The defaults of shaker-md's resting rules: v_rest = 1e-3, t_c = 1e-5, v_freeze = 1e-2.
Layer layer(double L, double gamma, double fstar, double v_rest = 1e-3, double tc = 1e-5, double v_freeze = 1e-2) {
  Layer l;
  const double w = 2 * std::numbers::pi * fstar / std::sqrt(5.4), A = gamma / (w * w);
  l.T = 2 * std::numbers::pi / w;
  l.cfg.lx = l.cfg.ly = L;
  l.cfg.lz = 200;
  l.cfg.plate = md::Plate(md::PlateMotion::sinusoidal, A, w);
  l.cfg.pair = md::Restitution{md::RestitutionLaw::bizon, 0.7};
  l.cfg.wall = l.cfg.pair;
  l.cfg.v_rest = v_rest;
  l.cfg.tc = tc;
  l.cfg.v_freeze = v_freeze;
  if (const char* vr = std::getenv("MD_V_REST")) l.cfg.v_rest = std::atof(vr);
  if (const char* t = std::getenv("MD_TC")) l.cfg.tc = std::atof(t);
  if (const char* f = std::getenv("MD_V_FREEZE")) l.cfg.v_freeze = std::atof(f);
  if (std::getenv("MD_VALIDATE")) l.cfg.validate = true;  // every event checked (slow)
  l.n = std::llround(6 * L * L);
  return l;
}

std::vector<double> values_from_env(const char* name, std::vector<double> fallback) {
  const char* v = std::getenv(name);
  if (!v) return fallback;
  std::vector<double> out;
  std::istringstream in(v);
  for (double x; in >> x;) out.push_back(x);
  return out;
}

struct Stats {
  double mean = 0, se = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  double q = 0;
  for (double x : v) q += (x - s.mean) * (x - s.mean);
  s.se = std::sqrt(q / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return s;
}

}  // namespace

TEST(MdValidation, HardCasesRunWithoutStallOverlapOrLostParticle) {
  // The sweep: Gamma 1.0 ... 3.0 x f* 0.15 ... 0.6, 100 cycles each, paper physics with the
  // resting rules (v_rest, t_c, riding), in a 4 x 4 box (96 particles: the rules and the plate act per
  // particle, the box only sets the cost). A stall (a Zeno sequence: events without progress of time) is
  // caught by bounding the events of every cycle at 2e6 per particle; a sequence that never ends would
  // also hang advance_to and hit the ctest timeout. Measured with riding (docs/md.md): a layer resting on
  // the plate all cycle (Gamma = 1.0) costs 14-102 collisions per particle per cycle (1e4 in the first
  // cycle, while the packing settles); the costliest cases are the small box's dense TC-elastic clusters
  // in flight at Gamma = 1.5-2.0 and low f* (1.4e4-4.4e4 per particle per cycle, at most 4.4e5 in one cycle:
  // the bound is 4.5x that). Before riding the resting layer cost 1.8e5, in bursts of 1e5 per particle
  // within 1/100 cycle. Overlaps and particles below the plate or outside their cells by a full state
  // check every 10 cycles; a lost particle by the particle count and the box bounds.
  const int cycles = std::getenv("MD_SWEEP_CYCLES") ? std::atoi(std::getenv("MD_SWEEP_CYCLES")) : 100;
  for (double gamma : values_from_env("MD_SWEEP_GAMMAS", {1.0, 1.5, 2.0, 2.5, 3.0})) {
    for (double fstar : values_from_env("MD_SWEEP_FSTARS", {0.15, 0.3, 0.45, 0.6})) {
      Layer l = layer(4, gamma, fstar);
      const double A = l.cfg.plate.amplitude();
      const md::InitialState s = md::loose_packing(4, 4, l.n, 2 * A + 0.55, 0.1, 1);
      md::Engine e(l.cfg);
      e.set_particles(s.r, s.v, 0.0);
      e.start(0.0);
      bool ok = true;
      std::uint64_t worst = 0;  // most events in one cycle
      for (int k = 1; k <= cycles && ok; ++k) {
        const std::uint64_t before = e.counters().total();
        e.advance_to(k * l.T);
        worst = std::max(worst, e.counters().total() - before);
        if (std::getenv("MD_SWEEP_VERBOSE"))
          std::printf("  cycle %d: %.4g events per particle, %zu riding, %llu freezes, %llu detaches\n", k,
                      static_cast<double>(e.counters().total() - before) / static_cast<double>(l.n), e.riding_count(),
                      static_cast<unsigned long long>(e.counters().freezes),
                      static_cast<unsigned long long>(e.counters().detaches));
        if (e.counters().total() - before > 2000000ull * static_cast<std::uint64_t>(l.n)) ok = false;
        if (k % 10 == 0 || k == cycles) {
          const md::StateCheck c = e.check_state(e.now());
          EXPECT_EQ(c.overlaps, 0u) << "Gamma " << gamma << " f* " << fstar << " cycle " << k;
          EXPECT_EQ(c.below_plate, 0u) << "Gamma " << gamma << " f* " << fstar << " cycle " << k;
          EXPECT_EQ(c.wrong_cell, 0u) << "Gamma " << gamma << " f* " << fstar << " cycle " << k;
          EXPECT_GT(c.min_distance, 1 - 1e-10);
        }
      }
      EXPECT_TRUE(ok) << "stall at Gamma " << gamma << " f* " << fstar;
      EXPECT_EQ(e.size(), static_cast<std::size_t>(l.n));
      for (std::size_t i = 0; i < e.size(); ++i) {
        const md::Vec3 r = e.position(i, e.now());
        EXPECT_TRUE(r.x >= -1e-9 && r.x <= 4 + 1e-9 && r.y >= -1e-9 && r.y <= 4 + 1e-9 && r.z < 199.5 &&
                    r.z >= l.cfg.plate.z(e.now()) + 0.5 - 1e-10)
            << "particle " << e.id(i) << " lost at Gamma " << gamma << " f* " << fstar;
      }
      std::printf(
          "sweep: Gamma %.2f f* %.2f: %d cycles, %.4g collisions per particle per cycle, %.3g%% TC-elastic, "
          "%llu rests, at most %.3g events per particle in one cycle\n",
          gamma, fstar, cycles,
          static_cast<double>(e.counters().pair + e.counters().plate) / (static_cast<double>(l.n) * cycles),
          100.0 * static_cast<double>(e.counters().tc_elastic) /
              static_cast<double>(std::max<std::uint64_t>(1, e.counters().pair + e.counters().plate)),
          static_cast<unsigned long long>(e.counters().rests), static_cast<double>(worst) / static_cast<double>(l.n));
    }
  }
}

TEST(MdValidation, RestingRulesChangeNoObservableBeyondTolerance) {
  // The thresholds varied by 10x down and up from the defaults (v_rest, t_c, v_freeze) = (1e-3, 1e-5, 1e-2) at the
  // paper's Gamma = 2.2, f* = 0.4174, in an 8 x 8 box, 5 realisations each of 10 + 60 cycles. The
  // per-cycle samples are correlated (a realisation can sit in a patterned or a flatter state for tens
  // of cycles), so the error is the realisation-to-realisation standard error. Stated tolerances, each
  // also within 3 combined standard errors: the energy dissipated per particle per cycle within 1%, the
  // mean layer height above the plate within 3%, <psi^2> on 2 sigma bins at phase 0 within 10%.
  // The collision count is printed, not asserted: it is a cost, not an observable, and it does move
  // (measured: 56.3 +- 0.6 per particle per cycle at the defaults, 61 +- 5 at 10x, 67 +- 7 at 0.1x):
  // v_rest = 1e-2 lets rested particles hop into chains of tiny collisions, t_c = 1e-6 lets rare
  // cluster quasi-collapses run longer; neither changes the energy or the height.
  const int seeds = 5, transient = 10, average = 60;
  struct Obs {
    std::vector<double> height, coll, diss, psi2;
  };
  auto measure = [&](double v_rest, double tc, double v_freeze) {
    Obs o;
    for (int seed = 1; seed <= seeds; ++seed) {
      Layer l = layer(8, 2.2, 0.4174, v_rest, tc, v_freeze);
      const double A = l.cfg.plate.amplitude();
      const md::InitialState s = md::loose_packing(8, 8, l.n, 2 * A + 0.55, 0.1, static_cast<std::uint64_t>(seed));
      md::Engine e(l.cfg);
      e.set_particles(s.r, s.v, 0.0);
      e.start(0.0);
      double h = 0, c = 0, d = 0, p2 = 0;
      for (int k = 1; k <= transient + average; ++k) {
        const md::EventCounters c0 = e.counters();
        const double d0 = e.tally().dissipated();
        e.advance_to(k * l.T);
        e.reorder();
        if (k <= transient) continue;
        h += (e.potential_energy(e.now()) / static_cast<double>(l.n) - l.cfg.plate.z(e.now())) / average;
        c += static_cast<double>(e.counters().pair + e.counters().plate - c0.pair - c0.plate) /
             static_cast<double>(l.n) / average;
        d += (e.tally().dissipated() - d0) / static_cast<double>(l.n) / average;
        pattern::BinAccumulator bins(4, 4, 8, 8);
        for (std::size_t q = 0; q < e.size(); ++q) {
          const md::Vec3 r = e.position(e.local(q), e.now());
          bins.add(r.x, r.y, r.z);
        }
        p2 += pattern::analyze(bins.finish()).psi2 / average;
      }
      o.height.push_back(h);
      o.coll.push_back(c);
      o.diss.push_back(d);
      o.psi2.push_back(p2);
    }
    return o;
  };
  const Obs ref = measure(1e-3, 1e-5, 1e-2);
  struct Rules {
    double vr, tc, vf;
  };
  // Each rule on its own: v_rest and t_c together 10x down and up (riding at its default), v_freeze 10x
  // down, 10x up and off (v_rest, t_c at theirs). Measured (dissipation, height, <psi^2>): riding off and
  // at 1e-3 give the same trajectories (it never acts there, as v_rest = 1e-3 never does), 0.07%, 0.5%,
  // 1.5% from the default (under one standard error); at 0.1: -0.4%, -0.1%, -3%. (All three raised
  // together, 1e-2/1e-4/0.1, moved the dissipation by 0.56%, 3.4 standard errors: not a combination
  // the defaults come near.)
  for (auto [vr, tc, vf] : {Rules{1e-4, 1e-6, 1e-2}, Rules{1e-2, 1e-4, 1e-2}, Rules{1e-3, 1e-5, 1e-3},
                            Rules{1e-3, 1e-5, 0.1}, Rules{1e-3, 1e-5, 0.0}}) {
    const Obs o = measure(vr, tc, vf);
    auto check = [&](const char* what, const std::vector<double>& a, const std::vector<double>& b, double rel) {
      const Stats x = stats(a), y = stats(b);
      const double diff = std::fabs(x.mean - y.mean), se = std::hypot(x.se, y.se);
      std::printf("rules %g/%g/%g vs 1e-3/1e-5/1e-2: %s %.5g +- %.2g vs %.5g +- %.2g\n", vr, tc, vf, what, y.mean, y.se,
                  x.mean, x.se);
      EXPECT_LT(diff, rel * x.mean) << what << " (v_rest " << vr << ", tc " << tc << ", v_freeze " << vf << ")";
      EXPECT_LT(diff, 3 * se + 1e-12) << what << " (v_rest " << vr << ", tc " << tc << ", v_freeze " << vf << ")";
    };
    check("energy dissipated", ref.diss, o.diss, 0.01);
    check("layer height", ref.height, o.height, 0.03);
    check("<psi^2> (2 sigma bins)", ref.psi2, o.psi2, 0.10);
    const Stats x = stats(ref.coll), y = stats(o.coll);
    std::printf("rules %g/%g/%g vs 1e-3/1e-5/1e-2: collisions %.4g +- %.2g vs %.4g +- %.2g (not asserted)\n", vr, tc,
                vf, y.mean, y.se, x.mean, x.se);
  }
}

TEST(MdValidation, DenseElasticGasRunsTenToTheEightEventsWithoutOverlapOrZeroTimeLoop) {
  // validation.md A10.1 (the round-off trap of Bannerman et al. 2014): after every event a pair sits at
  // |r| = sigma (1 +- 1e-16); a code that predicts a new collision of a receding pair, or repairs
  // overlaps by moving particles, either lets pairs tunnel or loops on zero-time collisions. Dense
  // elastic gas, phi = 0.45 (the dense fluid just below freezing), N = 2048, no gravity, periodic, 10^8
  // events in blocks of 10^6. Every block: no overlap deeper than 1e-10 sigma (check_state over all
  // pairs in neighbouring cells), time advanced, and the pair-collision rate per unit time within 5 % of
  // the run's mean (a zero-time loop would multiply it; measured 1.0 %, the first block holding the
  // melting of the fcc start); at the end energy conserved to 1e-9 relative (round-off random walk over
  // 10^8 events: measured 1.1e-11) and no prediction executed late by round-off more than once per 10^4
  // events (measured: none). Smallest distance measured 1 + 3.3e-15. 3.5 min on one core.
  md::InitialState s;
  const double L = md::fcc_gas(8, 0.45, 1.0, 7, s);
  md::EngineConfig c;
  c.lx = c.ly = c.lz = L;
  c.bottom = md::Bottom::periodic;
  c.gravity = 0;
  c.ceiling = false;
  c.pair = md::Restitution{md::RestitutionLaw::constant, 1.0};
  c.wall = c.pair;
  md::Engine e(c);
  e.set_particles(s.r, s.v, 0.0);
  e.start(0.0);
  const double E0 = e.kinetic_energy(0.0);
  const int blocks = 100;
  std::vector<double> rate;
  double t_prev = e.now(), min_dist = 1e300;
  std::uint64_t pair_prev = 0, overlaps = 0, wrong_cell = 0;
  for (int b = 0; b < blocks; ++b) {
    const std::uint64_t target = e.counters().total() + 1000000;
    while (e.counters().total() < target) e.step(std::min<std::uint64_t>(10000, target - e.counters().total()));
    const double t = e.now();
    ASSERT_GT(t, t_prev) << "block " << b;
    rate.push_back(double(e.counters().pair - pair_prev) / (t - t_prev));
    const md::StateCheck sc = e.check_state(t);
    overlaps += sc.overlaps, wrong_cell += sc.wrong_cell;
    min_dist = std::min(min_dist, sc.min_distance);
    t_prev = t, pair_prev = e.counters().pair;
  }
  const double E1 = e.kinetic_energy(e.now());
  double mean = 0, worst = 0;
  for (double r : rate) mean += r / blocks;
  for (double r : rate) worst = std::max(worst, std::fabs(r / mean - 1));
  std::printf(
      "A10.1: %llu events (%llu pair), t = %.1f, smallest distance %.17g, overlaps %llu, energy change %.2e, "
      "block rates within %.2e of the mean, clamped %llu\n",
      (unsigned long long)e.counters().total(), (unsigned long long)e.counters().pair, e.now(), min_dist,
      (unsigned long long)overlaps, std::fabs(E1 / E0 - 1), worst, (unsigned long long)e.counters().clamped);
  EXPECT_EQ(overlaps, 0u);
  EXPECT_EQ(wrong_cell, 0u);
  EXPECT_GT(min_dist, 1 - 1e-10);
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(std::fabs(E1 / E0 - 1), 1e-9);
  EXPECT_LT(double(e.counters().clamped), 1e-4 * double(e.counters().total()));
}
