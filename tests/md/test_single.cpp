// One particle on a plate: the Zeno drop with the resting-contact rule (validation.md A5) and the
// bouncing ball on a sinusoidal plate against the exact bouncing-ball map (A6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "md/engine.hpp"
#include "md/initial_state.hpp"

namespace {

md::EngineConfig one_particle(md::Plate plate, md::Restitution wall, double v_rest) {
  md::EngineConfig c;
  c.lx = c.ly = 4;  // a small periodic box (>= 3 cells); one particle never meets an image of itself
  c.lz = 200;
  c.plate = plate;
  c.wall = wall;
  c.pair = wall;
  c.v_rest = v_rest;
  return c;
}

// Runs one event at a time until the particle's collision count reaches `count`; returns the time.
double run_to_count(md::Engine& e, std::uint32_t count) {
  while (e.collisions_of(0) < count) e.step(1);
  return e.stamp(0);
}

}  // namespace

TEST(MdSingle, DropOnStaticPlateComesToRestWhenTheLawSays) {
  // A5. Dropped from rest at height h0 = 10 (centre at 10.5) onto a fixed plate, constant e = 0.7: impacts
  // at t_1 = sqrt(2 h0 / g) with speed v_1 = sqrt(2 g h0), then speeds v_k = e^(k-1) v_1 and flight times
  // 2 e^k v_1 / g, accumulating at t_inf = t_1 + 2 e v_1 / (g (1 - e)) = 25.342 (infinitely many bounces).
  // Resting rule: the first impact whose rebound e v_k is below v_rest leaves at v_rest instead. That is
  // impact k = min{k : e^k v_1 < v_rest}, at t_r = t_inf - 2 e^k v_1 / (g (1 - e)), so
  // t_inf - 2 v_rest / (g (1 - e)) < t_r <= t_inf: the rule's stated tolerance. After it the particle
  // hops with apex v_rest^2 / (2 g) above the plate, forever, and is never below the plate.
  const double e = 0.7, h0 = 10, g = 1;
  for (double v_rest : {1e-3, 1e-2}) {
    md::Engine eng(one_particle(md::Plate(md::PlateMotion::fixed, 0, 1, 0.0),
                                md::Restitution{md::RestitutionLaw::constant, e}, v_rest));
    const md::Vec3 r{2.0, 2.0, h0 + 0.5}, v{0, 0, 0};
    eng.set_particles(std::span(&r, 1), std::span(&v, 1), 0.0);
    eng.start(0.0);
    const double v1 = std::sqrt(2 * g * h0), t1 = std::sqrt(2 * h0 / g);
    const double t_inf = t1 + 2 * e * v1 / (g * (1 - e));
    EXPECT_NEAR(t_inf, 25.342, 5e-4);
    int k = 1;
    while (std::pow(e, k) * v1 >= v_rest) ++k;
    const double t_rest_expected = t_inf - 2 * std::pow(e, k) * v1 / (g * (1 - e));
    // Bounce k is the k-th collision.
    const double t_rest = run_to_count(eng, static_cast<std::uint32_t>(k));
    EXPECT_EQ(eng.counters().rests, 1u) << "v_rest = " << v_rest;
    EXPECT_NEAR(t_rest, t_rest_expected, 1e-9 * t_inf);
    EXPECT_GT(t_rest, t_inf - 2 * v_rest / (g * (1 - e)));
    EXPECT_LE(t_rest, t_inf);
    // Resting: 2000 micro-hops, apex v_rest^2 / 2g, period 2 v_rest / g; never below the plate.
    double zmax = 0, zmin = 1e9;
    for (int h = 0; h < 2000; ++h) {
      const double t = run_to_count(eng, eng.collisions_of(0) + 1);
      const double apex = t + v_rest / g;
      zmax = std::max(zmax, eng.position(0, apex).z - 0.5);
      zmin = std::min(zmin, eng.position(0, t).z - 0.5);
    }
    EXPECT_NEAR(zmax, v_rest * v_rest / (2 * g), 1e-12);
    EXPECT_GE(zmin, -1e-12);
    EXPECT_NEAR(eng.now() - t_rest, 2000 * 2 * v_rest / g, 1e-9 * eng.now());
  }
}

TEST(MdSingle, DropWithBizonLawMatchesTheMapOfTheLaw) {
  // The same drop with the velocity-dependent law e(v) = 1 - 0.3 v^(3/4) (v < 1), 0.7 above. The map
  // v_{k+1} = e(v_k) v_k still converges in finite time (validation.md A5: v_k ~ k^(-4/3)), so the rule
  // is needed; the rest time is that of the map iterated here independently, to round-off.
  const md::Restitution law{md::RestitutionLaw::bizon, 0.7};
  const double h0 = 2, g = 1, v_rest = 1e-3;
  md::Engine eng(one_particle(md::Plate(md::PlateMotion::fixed, 0, 1, 0.0), law, v_rest));
  const md::Vec3 r{2.0, 2.0, h0 + 0.5}, v{0, 0, 0};
  eng.set_particles(std::span(&r, 1), std::span(&v, 1), 0.0);
  eng.start(0.0);
  double t = std::sqrt(2 * h0 / g), u = std::sqrt(2 * g * h0);
  std::uint32_t k = 1;
  while (law(u) * u >= v_rest) {
    u = law(u) * u;
    t += 2 * u / g;
    ++k;
  }
  EXPECT_GT(k, 100u);  // many bounces: the law alone does not stop them
  const double t_rest = run_to_count(eng, k);
  EXPECT_EQ(eng.counters().rests, 1u);
  EXPECT_NEAR(t_rest, t, 1e-9 * t);
}

namespace {

// Flight times (in periods) of a ball on z_p = A (1 + sin w t), started on the period-1 orbit's takeoff
// (perturbed by `kick` in velocity), after skipping `skip` bounces.
std::vector<double> flights(double gamma, double e, double kick, int skip, int keep, double t_shift = 0) {
  const double w = 2 * std::numbers::pi, T = 1.0, g = 1.0, A = gamma * g / (w * w);
  const double gamma1 = std::numbers::pi * (1 - e) / (1 + e);
  // Impact phase of the stable branch (sin phi > 0); below Gamma_1 (no orbit) start at phase 0.
  const double phi = gamma > gamma1 ? std::acos(gamma1 / gamma) : 0.0;
  const md::Plate plate(md::PlateMotion::sinusoidal, A, w);
  // v_rest = 1e-6, far below the orbit's speeds (~0.5): below Gamma_1 the ball chatters into a Zeno
  // sequence, which without the resting rule would never end.
  md::Engine eng(one_particle(plate, md::Restitution{md::RestitutionLaw::constant, e}, 1e-6));
  const double t0 = t_shift + phi / w;
  const md::Vec3 r{2.0, 2.0, plate.z(t0) + 0.5};
  const md::Vec3 v{0, 0, std::numbers::pi * g / w * (1 + kick)};  // takeoff speed pi g / omega
  eng.set_particles(std::span(&r, 1), std::span(&v, 1), t0);
  eng.start(t0);
  std::vector<double> out;
  double last = t0;
  for (int b = 0; b < skip + keep; ++b) {
    const double t = run_to_count(eng, eng.collisions_of(0) + 1);
    if (b >= skip) out.push_back((t - last) / T);
    last = t;
  }
  return out;
}

}  // namespace

TEST(MdSingle, BouncingBallPeriodOneOrbitBetweenTheExactThresholds) {
  // A6: the exact bouncing-ball map (no high-bounce approximation). Plate z_p = A sin(w t) (+A), period
  // T = 2 pi / w, Gamma = A w^2 / g, ball leaving at t_k (phase phi_k = w t_k) with lab velocity u_k:
  //   flight: A sin(w t_k) + u_k tau - g tau^2 / 2 = A sin(w t_{k+1}),  tau = t_{k+1} - t_k,
  //   impact: u_{k+1} = (1 + e) V_{k+1} - e (u_k - g tau),              V = A w cos(w t_{k+1}).
  // Period-1 orbit: tau = T, so the ball returns at the speed it left: u = g T / 2 = pi g / w, and the
  // impact rule gives V = u (1 - e) / (1 + e), i.e. Gamma cos(phi*) = pi (1 - e) / (1 + e) = Gamma_1:
  // it exists for Gamma >= Gamma_1. Linearising both equations at the orbit (u + V = 2u / (1 + e),
  // g T = 2u, a = g Gamma sin phi*):
  //   dt' = dt + (1 + e) / g du,
  //   du' = -(1 + e) a dt + [e^2 - (1 + e)^2 a / g] du,
  // with determinant e^2 and trace 1 + e^2 - (1 + e)^2 Gamma sin phi*. A 2x2 map with det e^2 < 1 is
  // stable iff |trace| < 1 + det: trace < 1 + e^2 needs sin phi* > 0 (the branch phi* = +acos(Gamma_1 /
  // Gamma), impact while the plate rises above mid height), and trace > -(1 + e^2) needs
  // Gamma sin phi* < 2 (1 + e^2) / (1 + e)^2. With Gamma cos phi* = Gamma_1 the orbit is stable for
  //   Gamma_1 < Gamma < Gamma_2 = sqrt(Gamma_1^2 + [2 (1 + e^2) / (1 + e)^2]^2),
  // and at Gamma_2 an eigenvalue passes -1: period doubling (flight times alternate). For e = 0.5:
  // Gamma_1 = pi / 3 = 1.0472, Gamma_2 = 1.5268. The direct-simulation values of validation.md A6 (flight
  // times 1.04741 / 0.95259 at Gamma = 1.5368, 1.10472 / 0.89528 at 1.5768) are reproduced to 1e-3.
  const double e = 0.5, g1 = std::numbers::pi * (1 - e) / (1 + e);
  const double g2 = std::hypot(g1, 2 * (1 + e * e) / ((1 + e) * (1 + e)));
  EXPECT_NEAR(g1, 1.0472, 1e-4);
  EXPECT_NEAR(g2, 1.5268, 1e-4);
  // Inside the stable range: a perturbed start converges back to flights of exactly one period.
  for (double gamma : {1.1, 1.3, g2 - 0.01}) {
    const auto f = flights(gamma, e, 0.02, 3000, 4);
    for (double x : f) EXPECT_NEAR(x, 1.0, 1e-6) << "Gamma = " << gamma;
  }
  // Past Gamma_2 the orbit period-doubles: alternating flights, splitting ~ (Gamma - Gamma_2)^(1/2).
  for (auto [gamma, hi, lo] : {std::tuple{1.5368, 1.04741, 0.95259}, std::tuple{1.5768, 1.10472, 0.89528}}) {
    const auto f = flights(gamma, e, 0.0, 3000, 4);
    const double a = std::max(f[0], f[1]), b = std::min(f[0], f[1]);
    EXPECT_NEAR(a, hi, 1e-3) << "Gamma = " << gamma;
    EXPECT_NEAR(b, lo, 1e-3) << "Gamma = " << gamma;
    EXPECT_NEAR(f[0], f[2], 1e-6);  // period 2
  }
  // Bifurcation within 0.01 of Gamma_2: stable just below (above), split just above.
  const auto above = flights(g2 + 0.01, e, 0.0, 3000, 2);
  EXPECT_GT(std::fabs(above[0] - above[1]), 1e-2);
  // Below Gamma_1 there is no period-1 orbit: the flights are not all one period.
  const auto below = flights(g1 - 0.05, e, 0.0, 0, 50);
  double worst = 0;
  for (double x : below) worst = std::max(worst, std::fabs(x - 1.0));
  EXPECT_GT(worst, 1e-2);
}

TEST(MdSingle, BouncingBallIndependentOfTheTimeOrigin) {
  // validation.md A10.4: the plate phase is taken from the cycle count, so the same orbit started 10^4
  // periods later gives the same flights (up to the representation of the absolute time, ~1e-12).
  // (The transient from a kicked start at Gamma = 1.3, a sequence of 40 distinct flights.)
  const auto a = flights(1.3, 0.5, 0.05, 0, 40, 0.0);
  const auto b = flights(1.3, 0.5, 0.05, 0, 40, 1e4);
  for (int k = 0; k < 40; ++k) EXPECT_NEAR(a[k], b[k], 1e-9);
  EXPECT_GT(std::fabs(a[0] - 1.0), 1e-3);  // really a transient
}

TEST(MdSingle, DropRidesThePlateWhenTheLawSays) {
  // The drop of A5 with riding (v_freeze): the first impact whose rebound e v_k is below v_freeze makes
  // the particle ride the plate instead (impact k = min{k : e^k v_1 < v_freeze}, the same time formula as
  // the resting speed's, with v_freeze for v_rest); on a static plate it then rides for ever: exactly on
  // the plate, no event at all, its energy exactly the potential energy at rest.
  const double e = 0.7, h0 = 10, g = 1, v_freeze = 1e-2;
  md::EngineConfig c = one_particle(md::Plate(md::PlateMotion::fixed, 0, 1, 0.0),
                                    md::Restitution{md::RestitutionLaw::constant, e}, 1e-3);
  c.v_freeze = v_freeze;
  md::Engine eng(c);
  const md::Vec3 r{2.0, 2.0, h0 + 0.5}, v{0, 0, 0};
  eng.set_particles(std::span(&r, 1), std::span(&v, 1), 0.0);
  eng.start(0.0);
  const double v1 = std::sqrt(2 * g * h0), t1 = std::sqrt(2 * h0 / g);
  const double t_inf = t1 + 2 * e * v1 / (g * (1 - e));
  int k = 1;
  while (std::pow(e, k) * v1 >= v_freeze) ++k;
  const double t_ride = t_inf - 2 * std::pow(e, k) * v1 / (g * (1 - e));
  const double t = run_to_count(eng, static_cast<std::uint32_t>(k));
  EXPECT_NEAR(t, t_ride, 1e-9 * t_inf);
  EXPECT_TRUE(eng.riding(0));
  EXPECT_EQ(eng.counters().freezes, 1u);
  EXPECT_EQ(eng.counters().rests, 0u);
  const std::uint64_t events = eng.counters().total();
  eng.advance_to(t + 1000);
  EXPECT_EQ(eng.counters().total(), events);  // no event while riding a static plate
  EXPECT_EQ(eng.position(0, eng.now()).z, 0.5);
  EXPECT_EQ(eng.velocity(0, eng.now()).z, 0.0);
  // Energy: everything above the plate was dissipated (the drop's potential energy g h0).
  EXPECT_NEAR(eng.tally().dissipated(), g * h0, 1e-12 * g * h0);
}

TEST(MdSingle, RidingBallLeavesThePlateWhenItsDecelerationReachesG) {
  // A ball on a sinusoidal plate (Gamma = 2, T = 1) with a strongly inelastic constant e = 0.3 and
  // v_freeze = 0.05: after each landing it comes to ride the plate within a few bounces, and it must then
  // leave exactly where a resting ball does: when the plate's acceleration falls to -g, at phase
  // asin(1/Gamma) = pi/6, with the plate's velocity A w cos(pi/6), on the plate. Checked for 6 takeoffs.
  const double gamma = 2, w = 2 * std::numbers::pi, g = 1, A = gamma * g / (w * w);
  md::EngineConfig c = one_particle(md::Plate(md::PlateMotion::sinusoidal, A, w),
                                    md::Restitution{md::RestitutionLaw::constant, 0.3}, 1e-3);
  c.v_freeze = 0.05;
  md::Engine eng(c);
  const md::Vec3 r{2.0, 2.0, 2 * A + 0.6}, v{0, 0, 0};
  eng.set_particles(std::span(&r, 1), std::span(&v, 1), 0.0);
  eng.start(0.0);
  int takeoffs = 0;
  bool was_riding = false;
  for (int n = 0; n < 200000 && takeoffs < 6; ++n) {
    eng.step(1);
    const bool riding = eng.riding(0);
    if (was_riding && !riding) {
      const double t = eng.now();
      EXPECT_NEAR(c.plate.phase(t), std::numbers::pi / 6, 1e-12) << "takeoff " << takeoffs;
      EXPECT_NEAR(eng.velocity(0, t).z, A * w * std::cos(std::numbers::pi / 6), 1e-12);
      EXPECT_NEAR(eng.position(0, t).z - 0.5 - c.plate.z(t), 0.0, 1e-12);
      ++takeoffs;
    }
    was_riding = riding;
  }
  EXPECT_EQ(takeoffs, 6);
  EXPECT_EQ(eng.counters().detaches, 6u);
}

namespace {

// An L x L layer of the paper's physics (Bizon law, e = 0.7, H = 5.4 for f*) with shaker-md's resting
// rules (v_rest 1e-3, t_c 1e-5, riding 1e-2); T the plate period.
struct PaperLayer {
  md::EngineConfig cfg;
  double T = 0;
};
PaperLayer paper_layer(double L, double gamma, double fstar) {
  PaperLayer l;
  const double w = 2 * std::numbers::pi * fstar / std::sqrt(5.4);
  l.T = 2 * std::numbers::pi / w;
  l.cfg.lx = l.cfg.ly = L;
  l.cfg.lz = 200;
  l.cfg.plate = md::Plate(md::PlateMotion::sinusoidal, gamma / (w * w), w);
  l.cfg.pair = l.cfg.wall = md::Restitution{md::RestitutionLaw::bizon, 0.7};
  l.cfg.v_rest = 1e-3;
  l.cfg.tc = 1e-5;
  l.cfg.v_freeze = 1e-2;
  return l;
}

}  // namespace

TEST(MdSingle, RidingLayerRestartsBitForBitAndBalancesEnergy) {
  // A 4 x 4 layer (96 grains) at Gamma = 1, f* = 0.3 rides the plate most of each cycle. (1) Restart:
  // the records and accumulators taken mid-cycle while particles ride, restored into a new engine,
  // continue exactly as the unbroken run (every stored double and counter). (2) The energy identity
  // with riding particles: kinetic + potential energy change = plate work - dissipation, to round-off.
  const PaperLayer l = paper_layer(4, 1.0, 0.3);
  const md::EngineConfig& c = l.cfg;
  const double T = l.T;
  const md::InitialState s = md::loose_packing(4, 4, 96, 2 * c.plate.amplitude() + 0.55, 0.1, 3);
  md::Engine a(c);
  a.set_particles(s.r, s.v, 0.0);
  a.start(0.0);
  const double e0 = a.kinetic_energy(0.0) + a.potential_energy(0.0);
  const double t_cut = 3.75 * T;
  a.advance_to(t_cut);
  EXPECT_GT(a.riding_count(), 0u);
  md::Engine b(c);
  b.restore(a.records());
  b.restore_accumulators(a.counters(), a.tally());
  b.start(t_cut);
  a.advance_to(6 * T);
  b.advance_to(6 * T);
  const auto ra = a.records(), rb = b.records();
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(std::memcmp(&ra[i].x, &rb[i].x, 7 * sizeof(double)), 0) << "particle " << i;
    EXPECT_EQ(ra[i].count, rb[i].count);
    EXPECT_EQ(ra[i].frozen, rb[i].frozen);
  }
  EXPECT_EQ(a.counters().total(), b.counters().total());
  EXPECT_EQ(a.tally().plate_work, b.tally().plate_work);
  EXPECT_GT(a.counters().freezes, 0u);
  EXPECT_GT(a.counters().detaches, 0u);
  const double e1 = a.kinetic_energy(a.now()) + a.potential_energy(a.now());
  const double scale = a.tally().plate_work + a.tally().dissipated();
  EXPECT_NEAR(e1 - e0, a.tally().plate_work - a.tally().dissipated(), 1e-10 * scale);
  const md::StateCheck chk = a.check_state(a.now());
  EXPECT_EQ(chk.overlaps, 0u);
  EXPECT_EQ(chk.below_plate, 0u);
  EXPECT_EQ(chk.wrong_cell, 0u);
}

TEST(MdSingle, LayerAtRestOnThePlateCostsLittle) {
  // Regression for the Zeno cost of a resting layer (docs/md.md "Resting contact"): 96 grains at
  // Gamma = 1.0, f* = 0.15 (the plate never decelerates faster than g: the layer rests on it all cycle)
  // cost 1.3e5-1.8e5 collisions per particle per cycle with the resting speed and the TC rule alone, a
  // TC-elastic pile kept at their velocity floor. With riding (v_freeze = 1e-2) the packing settles in
  // cycle 1 (~1e4 per particle) and then rides: measured 906 per particle per cycle over 10 cycles. The
  // bound 3000 is 3x that; no overlap, none below the plate or outside its cell; all ride at the end.
  const PaperLayer l = paper_layer(4, 1.0, 0.15);
  const double T = l.T;
  const md::InitialState s = md::loose_packing(4, 4, 96, 2 * l.cfg.plate.amplitude() + 0.55, 0.1, 1);
  md::Engine e(l.cfg);
  e.set_particles(s.r, s.v, 0.0);
  e.start(0.0);
  const int cycles = 10;
  e.advance_to(cycles * T);
  const double per = static_cast<double>(e.counters().pair + e.counters().plate) / (96.0 * cycles);
  std::printf("resting layer: %.4g collisions per particle per cycle, %zu riding\n", per, e.riding_count());
  EXPECT_LT(per, 3000.0);
  EXPECT_EQ(e.riding_count(), 96u);
  const md::StateCheck chk = e.check_state(e.now());
  EXPECT_EQ(chk.overlaps, 0u);
  EXPECT_EQ(chk.below_plate, 0u);
  EXPECT_EQ(chk.wrong_cell, 0u);
}
