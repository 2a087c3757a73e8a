// Speed of the MD engine on the paper's scenes (f* = 0.4174, Gamma = 2.2, e(v) law, resting rules on),
// one core: pair+plate collisions per CPU second, all events per second, CPU seconds per plate cycle,
// collisions per particle per cycle (pair and plate separately from cell crossings and bookkeeping),
// engine memory per particle and the process's peak resident memory.
//
// Method: one state is warmed up (the loose packing falls onto the plate and settles), then copied into
// engines that differ only in a speed option -- the priority structure (tournament tree, calendar
// queue) and the deferred plate search (on, off) -- which give bit-identical trajectories and so do
// exactly the same work ("nohints": without the prediction's prefetch hints, likewise); "noride" turns riding off
// (-md_freeze_speed 0: slightly different trajectories, the cost of riding's contact searches); "reorderK" re-indexes
// the particles by cell K times per cycle instead of once (locality; each final state is compared with the default's).
// Variants are run interleaved, `repeats` times, `cycles` plate cycles each; medians are reported, and ratios against
// the default (tree, bound on) measured in the same run.
//
//   bench_md [L=42] [warmup_cycles=10] [cycles=3] [repeats=3] [variants=tree,calendar,nobound,noride,nohints,reorderK]
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "md/engine.hpp"
#include "md/initial_state.hpp"

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Current resident set size [bytes] (Linux /proc/self/statm).
double resident_bytes() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * 4096.0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

struct Variant {
  std::string name;
  md::QueueKind queue;
  bool bound;
  double v_freeze = 1e-2;  // riding (shaker-md's default); "noride" turns it off (not the same trajectories)
  bool hints = true;       // "nohints": without the engine's prefetch hints for a prediction's own records
  int reorders = 1;        // "reorderK": re-index the particles K times per cycle instead of once
};

}  // namespace

int main(int argc, char** argv) {
  const double rss0 = resident_bytes();  // libraries loaded, no particle yet
  const double L = argc > 1 ? std::atof(argv[1]) : 42;
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 10;
  const int cycles = argc > 3 ? std::atoi(argv[3]) : 3;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 3;
  const std::string which = argc > 5 ? argv[5] : "tree,calendar,nobound";

  const double H = 5.4, fstar = 0.4174, gamma = 2.2;
  const double w = 2 * std::numbers::pi * fstar / std::sqrt(H), A = gamma / (w * w), T = 2 * std::numbers::pi / w;
  md::EngineConfig c;
  c.lx = c.ly = L;
  c.lz = 200;
  c.plate = md::Plate(md::PlateMotion::sinusoidal, A, w);
  c.pair = md::Restitution{md::RestitutionLaw::bizon, 0.7};
  c.wall = c.pair;
  c.v_rest = 1e-3;
  c.tc = 1e-5;
  c.v_freeze = 1e-2;
  const long long n = std::llround(6 * L * L);
  std::printf("bench_md: %gx%g, N = %lld, f* = %g, Gamma = %g, warm-up %d cycles, %d cycles x %d repeats\n", L, L, n,
              fstar, gamma, warmup, cycles, repeats);

  std::vector<md::ParticleRecord> state;
  double t_start = 0;
  {
    md::Engine warm(c);  // destroyed before the measurements (peak memory: one engine at a time)
    const md::InitialState s = md::loose_packing(L, L, n, 2 * A + 0.55, 0.1, 1);
    warm.set_particles(s.r, s.v, 0.0);
    warm.start(0.0);
    const double t0 = cpu_seconds();
    for (int k = 1; k <= warmup; ++k) {
      warm.advance_to(k * T);
      warm.reorder();
    }
    std::printf("warm-up: %.1f CPU s, %.1f collisions per particle per cycle over the warm-up\n", cpu_seconds() - t0,
                static_cast<double>(warm.counters().pair + warm.counters().plate) / (n * std::max(warmup, 1)));
    state = warm.records();
    t_start = warm.now();
  }

  std::vector<Variant> variants;
  std::stringstream ss(which);
  for (std::string v; std::getline(ss, v, ',');) {
    if (v == "tree") variants.push_back({v, md::QueueKind::tournament, true});
    if (v == "calendar") variants.push_back({v, md::QueueKind::calendar, true});
    if (v == "nobound") variants.push_back({v, md::QueueKind::tournament, false});
    if (v == "noride") variants.push_back({v, md::QueueKind::tournament, true, 0.0});
    if (v == "nohints") variants.push_back({v, md::QueueKind::tournament, true, 1e-2, false});
    if (v.rfind("reorder", 0) == 0 && v.size() > 7)
      variants.push_back({v, md::QueueKind::tournament, true, 1e-2, true, std::max(1, std::atoi(v.c_str() + 7))});
  }
  std::vector<std::vector<double>> sec(variants.size());
  md::EventCounters per_cycle;
  std::size_t engine_bytes = 0;
  std::vector<md::ParticleRecord> end_state;  // variant 0's final state: the others must reproduce it
  std::vector<int> same(variants.size(), 1);
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      md::EngineConfig cv = c;
      cv.queue = variants[v].queue;
      cv.plate_bound = variants[v].bound;
      cv.v_freeze = variants[v].v_freeze;
      cv.prefetch_hints = variants[v].hints;
      md::Engine e(cv);
      e.restore(state);
      e.reorder();
      e.start(t_start);
      const double t0 = cpu_seconds();
      const int R = variants[v].reorders;
      for (int k = 1; k <= cycles; ++k) {
        for (int q = 1; q < R; ++q) {  // the extra re-indexings inside the cycle
          e.advance_to(t_start + (k - 1) * T + q * T / R);
          e.reorder();
        }
        e.advance_to(t_start + k * T);
        e.reorder();
      }
      sec[v].push_back((cpu_seconds() - t0) / cycles);
      if (v == 0) per_cycle = e.counters(), engine_bytes = e.memory_bytes();
      const std::vector<md::ParticleRecord> fin = e.records();
      if (v == 0 && r == 0) end_state = fin;
      const bool equal =
          fin.size() == end_state.size() && std::equal(fin.begin(), fin.end(), end_state.begin(), md::same_state);
      if (!equal) same[v] = 0;
    }
  }
  const double nn = static_cast<double>(n) * cycles;
  const double coll = static_cast<double>(per_cycle.pair + per_cycle.plate) / cycles;
  const double events = static_cast<double>(per_cycle.total()) / cycles;
  std::printf(
      "per particle per cycle: pair %.2f, plate %.2f, cell crossings %.2f, stale %.2f, plate bounds %.2f, "
      "exact plate searches %.2f; TC-elastic %.3g%%, rests %.3g per cycle, freezes %.3g per cycle, riding contact "
      "searches %.3g per particle per cycle (%.3g steps each)\n",
      per_cycle.pair / nn, per_cycle.plate / nn, per_cycle.cross / nn, per_cycle.stale / nn,
      per_cycle.bound_events / nn, per_cycle.plate_solves / nn,
      100.0 * per_cycle.tc_elastic / std::max<double>(1, per_cycle.pair + per_cycle.plate),
      static_cast<double>(per_cycle.rests) / cycles, static_cast<double>(per_cycle.freezes) / cycles,
      per_cycle.ride_searches / nn,
      static_cast<double>(per_cycle.ride_steps) / std::max<double>(1.0, static_cast<double>(per_cycle.ride_searches)));
  const double base = median(sec[0]);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const double s = median(sec[v]);
    std::printf(
        "%-9s %.3f CPU s/cycle (median of %d; min %.3f max %.3f), %.3g pair+plate collisions/s, %.3g "
        "events/s, time ratio to %s %.3f, final state %s\n",
        variants[v].name.c_str(), s, repeats, *std::min_element(sec[v].begin(), sec[v].end()),
        *std::max_element(sec[v].begin(), sec[v].end()), coll / s, events / s, variants[0].name.c_str(), s / base,
        same[v] ? "identical" : "DIFFERENT");
  }
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  std::printf(
      "memory: engine %.1f B/particle (%.2f MB); peak resident %.1f MB = %.0f B/particle (whole process: "
      "one engine, the initial packing and a copy of the state), %.1f MB of it before any particle (code, "
      "libraries): %.0f B/particle above that\n",
      static_cast<double>(engine_bytes) / n, engine_bytes / 1e6, ru.ru_maxrss / 1024.0, ru.ru_maxrss * 1024.0 / n,
      rss0 / 1048576.0, (ru.ru_maxrss * 1024.0 - rss0) / n);
  return 0;
}
