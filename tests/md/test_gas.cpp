// Elastic and inelastic hard-sphere gas in a periodic box without gravity (validation.md A2, A3, A4),
// an elastic layer over a static plate (A2b) and in equilibrium (A8), and the three-particle inelastic
// collapse (A9). Sizes are chosen to run in seconds; the tolerances are
// those of validation.md and are justified next to each check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "md/engine.hpp"
#include "md/initial_state.hpp"
#include "support/hydrostatic.hpp"

namespace {

md::EngineConfig gas_config(double L, double e) {
  md::EngineConfig c;
  c.lx = c.ly = c.lz = L;
  c.bottom = md::Bottom::periodic;
  c.gravity = 0;
  c.ceiling = false;
  c.pair = md::Restitution{md::RestitutionLaw::constant, e};
  c.wall = c.pair;
  return c;
}

// Runs until `collisions` more pair collisions have happened (whole events).
void run_collisions(md::Engine& e, std::uint64_t collisions) {
  const std::uint64_t target = e.counters().pair + collisions;
  while (e.counters().pair < target) e.step(std::min<std::uint64_t>(1000, target - e.counters().pair));
}

}  // namespace

TEST(MdGas, ElasticConservesEnergyAndMomentum) {
  // A2(a): e = 1, no gravity, periodic, N = 2048, phi = 0.3, 10^6 collisions. Event-driven dynamics is
  // exact between events, so the energy error only random-walks at round-off (~1e-16 per collision,
  // sqrt(1e6) steps -> ~1e-13): a bound of 1e-10 relative catches any systematic error (a wrong root,
  // an overlap repair, a missed collision).
  md::InitialState s;
  const double L = md::fcc_gas(8, 0.3, 1.0, 3, s);
  md::Engine e(gas_config(L, 1.0));
  e.set_particles(s.r, s.v, 0.0);
  e.start(0.0);
  const double E0 = e.kinetic_energy(0.0);
  const md::Vec3 P0 = e.momentum(0.0);
  run_collisions(e, 1000000);
  const double t = e.now();
  const double E1 = e.kinetic_energy(t);
  const md::Vec3 P1 = e.momentum(t);
  EXPECT_LT(std::fabs(E1 - E0) / E0, 1e-10);
  // Momentum: zero initially; round-off relative to the sum of |p| (N sqrt(3 T)).
  EXPECT_LT(md::norm(P1 - P0) / (2048 * std::sqrt(3.0)), 1e-12);
  const md::StateCheck c = e.check_state(t);
  EXPECT_EQ(c.overlaps, 0u);
  EXPECT_GT(c.min_distance, 1 - 1e-10);
  EXPECT_EQ(c.wrong_cell, 0u);
  EXPECT_EQ(e.counters().clamped, 0u);
}

TEST(MdGas, ElasticLayerOverStaticPlateConservesEnergy) {
  // A2(b): gravity, static plate and ceiling, e = e_w = 1: E_kin + sum g z is exact.
  md::EngineConfig c;
  c.lx = c.ly = 8;
  c.lz = 40;
  c.plate = md::Plate(md::PlateMotion::fixed, 0, 1, 0.0);
  c.pair = md::Restitution{md::RestitutionLaw::constant, 1.0};
  c.wall = c.pair;
  const md::InitialState s = md::loose_packing(8, 8, 384, 0.6, 2.0, 5);
  md::Engine e(c);
  e.set_particles(s.r, s.v, 0.0);
  e.start(0.0);
  const double E0 = e.kinetic_energy(0.0) + e.potential_energy(0.0);
  e.step(1000000);
  const double t = e.now();
  const double E1 = e.kinetic_energy(t) + e.potential_energy(t);
  EXPECT_LT(std::fabs(E1 - E0) / E0, 1e-10);
  EXPECT_GT(e.counters().plate, 10000u);
  const md::StateCheck k = e.check_state(t);
  EXPECT_EQ(k.overlaps, 0u);
  EXPECT_EQ(k.below_plate, 0u);
  EXPECT_EQ(k.wrong_cell, 0u);
}

TEST(MdGas, ElasticLayerOverStaticPlateFollowsTheHydrostaticProfile) {
  // A8 (the MD side of the bridge with the continuum's B6(a)): e = e_w = 1, static plate, N_L = 2 layers
  // (200 grains on 10 x 10), the energy set for T = 5 and T = 20 m g sigma (E/N = 3T/2 + z_cm of the
  // local-density profile at that T). Time averages over 4000 time units after 200 of equilibration
  // (sampled every time unit; 1.4e5 and 7e4 plate collisions):
  //  * contact theorem n(sigma/2+) T = N_L m g / sigma^2 with the contact density from the plate collision
  //    rate, rate/A = n_c sqrt(T / 2 pi) (Maxwellian impacts): exact in equilibrium; 1 % allows the
  //    statistics (0.3-0.4 %) and the O(1/N) microcanonical correction (measured -0.6 %, 0.0 %);
  //  * z_cm against the local-density (Carnahan-Starling hydrostatic) profile at the measured T, integrated
  //    independently (tests/support/hydrostatic.hpp; it gives validation.md's 7.3189 at T = 5): at T = 5
  //    within validation.md's 2 % (measured -1.8 %: the LDA leaves out the hard wall's adsorption, n_c =
  //    N_L g / T = 0.4 against the LDA's 0.24 at the plate, so the layer sits lower), at T = 20, where the
  //    layer is dilute, within 1 % (measured +0.36 %; the statistical error there is ~0.2 %: the
  //    tall layer's heights decorrelate over flights of ~6 time units);
  //  * T stays the initial energy's (elastic: conserved), within the LDA's error in z_cm.
  struct Case {
    double T, lz, tol;
  };
  for (const Case k : {Case{5.0, 80.0, 0.02}, Case{20.0, 300.0, 0.01}}) {
    md::EngineConfig c;
    c.lx = c.ly = 10;
    c.lz = k.lz;  // e^-16 of the density at the ceiling: it changes z_cm by < 1e-5
    c.plate = md::Plate(md::PlateMotion::fixed, 0, 1, 0.0);
    c.pair = md::Restitution{md::RestitutionLaw::constant, 1.0};
    c.wall = c.pair;
    const int n = 200;
    const double h = 1e-3;
    auto lda = [&](double T) {
      return test_support::centre_of_mass(test_support::profile_of_mass(2.0, T, 1.0, k.lz, h), h) + 0.5;
    };
    md::InitialState s = md::loose_packing(10, 10, n, 0.6, 1.0, 11);
    double ke = 0, pe = 0;
    for (int i = 0; i < n; ++i)
      ke += 0.5 * (s.v[i].x * s.v[i].x + s.v[i].y * s.v[i].y + s.v[i].z * s.v[i].z), pe += s.r[i].z;
    const double scale = std::sqrt((n * (1.5 * k.T + lda(k.T)) - pe) / ke);
    for (auto& v : s.v) v = scale * v;
    md::Engine e(c);
    e.set_particles(s.r, s.v, 0.0);
    e.start(0.0);
    e.advance_to(200.0);
    const std::uint64_t p0 = e.counters().plate;
    double zsum = 0, Tsum = 0;
    const int samples = 4000;
    for (int i = 1; i <= samples; ++i) {
      const double t = 200.0 + i;
      e.advance_to(t);
      zsum += e.potential_energy(t) / n;
      Tsum += 2 * e.kinetic_energy(t) / (3 * n);
    }
    const double zcm = zsum / samples, T = Tsum / samples;
    const double rate = static_cast<double>(e.counters().plate - p0) / (100.0 * samples);
    const double contact = rate * std::sqrt(2 * std::numbers::pi / T) * T;  // n_c T
    const double z_lda = lda(T);
    std::printf("T = %.4f, plate collisions %llu: n_c T = %.4f (N_L g = 2), z_cm = %.4f (LDA at this T %.4f)\n", T,
                static_cast<unsigned long long>(e.counters().plate - p0), contact, zcm, z_lda);
    EXPECT_NEAR(contact / 2.0, 1.0, 0.01) << k.T;
    EXPECT_NEAR(zcm / z_lda, 1.0, k.tol) << k.T;
    EXPECT_NEAR(T / k.T, 1.0, 0.05) << k.T;
    EXPECT_EQ(e.check_state(e.now()).overlaps, 0u);
  }
}

TEST(MdGas, ThreeParticleInelasticCollapseAndTheTCCure) {
  // A9 (McNamara & Young 1992): three particles on a line, the middle one at rest and the outer two
  // approaching it, collapse -- infinitely many collisions in a finite time -- if e < 7 - 4 sqrt(3) =
  // 0.0718, and separate after finitely many collisions above. Here the line is the x axis of a periodic
  // 200 x 4 x 4 box without gravity (collinear motion stays collinear: a 1-D system); gaps of 1 and 1.3
  // sigma, outer speeds +-1, so the collisions come at distinct times from t = 1 on.
  //  * e = 0.05 and 0.07, just below the threshold: the collision times accumulate at a finite time
  //    (measured 815 and 633 collisions, the last 100 within 1e-12 of each other, double precision ending
  //    the sequence) and the three are left at rest together;
  //  * e = 0.075, just above, and 0.10: finitely many collisions (measured 17 and 6), then the outer two
  //    recede and nothing more happens;
  //  * e = 0.05 with the TC rule (t_c = 1e-5, validation.md's cure): collisions within t_c of a particle's
  //    previous one are elastic, the collapse is cut off (measured 10 collisions) and the three separate.
  struct Outcome {
    std::vector<double> times;  // of the pair collisions
    double v[3];                // final speeds, sorted by position
  };
  auto line = [](double e, double tc) {
    md::EngineConfig c = gas_config(4.0, e);
    c.lx = 200;
    c.tc = tc;
    md::Engine eng(c);
    const std::vector<md::Vec3> r = {{98.0, 2, 2}, {100.0, 2, 2}, {102.3, 2, 2}};
    const std::vector<md::Vec3> v = {{1.0, 0, 0}, {0.0, 0, 0}, {-1.0, 0, 0}};
    eng.set_particles(r, v, 0.0);
    eng.start(0.0);
    Outcome o{};
    while (eng.now() < 20.0 && o.times.size() < 100000) {  // a bound, in case of an endless sequence
      const std::uint64_t before = eng.counters().pair;
      const double t_before = eng.now();
      eng.step(1);
      for (std::uint64_t k = before; k < eng.counters().pair; ++k) o.times.push_back(eng.now());
      if (eng.now() == t_before && eng.counters().pair == before) break;  // no event left (at rest)
    }
    const double t_end = std::max(20.0, eng.now());
    eng.advance_to(t_end);
    std::vector<std::pair<double, double>> xv;
    for (std::size_t i = 0; i < 3; ++i) xv.emplace_back(eng.position(i, t_end).x, eng.velocity(i, t_end).x);
    std::sort(xv.begin(), xv.end());
    for (int i = 0; i < 3; ++i) o.v[i] = xv[i].second;
    std::printf("e = %.3f, t_c = %g: %zu collisions, the last at t = %.15f; speeds %.3g %.3g %.3g\n", e, tc,
                o.times.size(), o.times.empty() ? 0.0 : o.times.back(), o.v[0], o.v[1], o.v[2]);
    return o;
  };
  for (double e : {0.05, 0.07}) {
    const Outcome o = line(e, 0.0);
    ASSERT_GT(o.times.size(), 200u) << e;
    EXPECT_LT(o.times.back() - o.times[o.times.size() - 100], 1e-12) << e;
    EXPECT_LT(o.times.back(), 2.0) << e;
    for (double v : o.v) EXPECT_LT(std::fabs(v), 1e-12) << e;
  }
  for (double e : {0.075, 0.10}) {
    const Outcome o = line(e, 0.0);
    EXPECT_LT(o.times.size(), 50u) << e;
    EXPECT_GT(o.v[2] - o.v[0], 0.0) << e;
  }
  const Outcome o = line(0.05, 1e-5);
  EXPECT_LT(o.times.size(), 50u);
  EXPECT_GT(o.v[2] - o.v[0], 1e-4);
}

TEST(MdGas, EnskogCollisionRateAndPressure) {
  // A3: e = 1 equation of state and collision frequency against Enskog theory with the
  // Carnahan-Starling contact value, within 1% (issue; validation.md asks 0.5% with >= 1e7 collisions).
  // N = 2048, 6e5 collisions after 100 collisions per particle of equilibration from FCC: statistical
  // error ~0.3%, finite-size corrections O(1/N), CS itself within 0.3% of exact MD below phi = 0.45.
  for (double phi : {0.1, 0.2, 0.3, 0.4}) {
    md::InitialState s;
    const double L = md::fcc_gas(8, phi, 1.0, 17, s);
    md::Engine e(gas_config(L, 1.0));
    e.set_particles(s.r, s.v, 0.0);
    e.start(0.0);
    run_collisions(e, 100 * 2048);
    const double t0 = e.now();
    const std::uint64_t c0 = e.counters().pair;
    const double v0 = e.tally().pair_virial;
    run_collisions(e, 600000);
    const double t1 = e.now();
    const double n = 2048, T = 2 * e.kinetic_energy(t1) / (3 * n);
    const double rate = 2.0 * static_cast<double>(e.counters().pair - c0) / (n * (t1 - t0));
    const double Z = 1 + (e.tally().pair_virial - v0) / (3 * n * T * (t1 - t0));
    const double g0 = test_support::carnahan_starling_g0(phi);
    const double rate_enskog = 24 * phi * g0 / std::sqrt(std::numbers::pi) * std::sqrt(T);
    const double Z_cs = (1 + phi + phi * phi - phi * phi * phi) / std::pow(1 - phi, 3);
    EXPECT_NEAR(rate / rate_enskog, 1.0, 0.01) << "phi = " << phi;
    EXPECT_NEAR(Z / Z_cs, 1.0, 0.01) << "phi = " << phi;
    EXPECT_EQ(e.check_state(t1).overlaps, 0u);
  }
}

TEST(MdGas, HomogeneousCoolingFollowsHaffInCollisions) {
  // A4: constant e = 0.9, no gravity: T(tau) = T0 exp(-(1 - e^2) tau / 3), tau = 2 N_coll / N, within 2%
  // of the exponent. The box (N = 2048 at phi = 0.1: L = 22.1 sigma = 18.7 mean free paths l0) is below
  // the shear-instability length L_c = 24.7 l0 at e = 0.9 (validation.md A4), so the state stays
  // homogeneous up to tau = 30. Each realisation starts from an elastic Maxwellian fluid (20 collisions
  // per particle). The energy lost per collision ~ v_n^2 has a relative spread of order 1, so one
  // realisation of 10^4 collisions scatters by ~1-2%: the 2% check is on the mean of 8 realisations
  // (statistical error ~0.5%); each one must lie within 6%. The Sonine correction at e = 0.9 (-0.4%)
  // is below the tolerance.
  const double e = 0.9, n = 2048;
  const double taus[3] = {10.0, 20.0, 30.0};
  double mean_ratio[3] = {0, 0, 0};
  const int runs = 8;
  for (int r = 0; r < runs; ++r) {
    md::InitialState s;
    const double L = md::fcc_gas(8, 0.1, 1.0, 100 + r, s);
    md::Engine el(gas_config(L, 1.0));
    el.set_particles(s.r, s.v, 0.0);
    el.start(0.0);
    run_collisions(el, 20 * 1024);
    md::Engine hc(gas_config(L, e));
    hc.restore(el.records());
    hc.start(el.now());
    const double T0 = 2 * hc.kinetic_energy(hc.now()) / (3 * n);
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t target = static_cast<std::uint64_t>(taus[k] * n / 2);
      run_collisions(hc, target - hc.counters().pair);
      const double tau_done = 2.0 * static_cast<double>(hc.counters().pair) / n;
      const double T = 2 * hc.kinetic_energy(hc.now()) / (3 * n);
      const double ratio = -std::log(T / T0) / ((1 - e * e) * tau_done / 3);
      EXPECT_NEAR(ratio, 1.0, 0.06) << "run " << r << " tau = " << tau_done;
      mean_ratio[k] += ratio / runs;
    }
    EXPECT_EQ(hc.check_state(hc.now()).overlaps, 0u);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean_ratio[k], 1.0, 0.02) << "tau = " << taus[k];
}

TEST(MdGas, StateCheckFindsPlantedOverlapsThroughThePeriodicImages) {
  // The checker behind every "no overlap" assertion above (and the -md_validate debug option) must see
  // what it is there to see: in a periodic 6^3 box, spheres 0.9 apart through the x boundary (minimum
  // image) and 0.2 apart through the z boundary are overlaps; a pair at exactly one diameter is not
  // (tolerance 1e-10); each pair is counted once.
  md::Engine e(gas_config(6.0, 1.0));
  const std::vector<md::Vec3> r = {{0.2, 3, 3}, {5.3, 3, 3}, {3, 1, 3}, {3, 2, 3}, {1, 5, 5.9}, {1, 5, 0.1}};
  const std::vector<md::Vec3> v(r.size(), md::Vec3{0, 0, 0});
  e.set_particles(r, v, 0.0);
  const md::StateCheck c = e.check_state(0.0);
  EXPECT_EQ(c.overlaps, 2u);
  EXPECT_NEAR(c.min_distance, 0.2, 1e-12);
  EXPECT_EQ(c.wrong_cell, 0u);
}
