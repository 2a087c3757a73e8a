#include "continuum/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "continuum/field_writer.hpp"
#include "continuum/grain_state.hpp"
#include "continuum/initial_condition.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/run_control.hpp"
#include "io/checkpoint.hpp"
#include "io/md_snapshot.hpp"
#include "io/provenance.hpp"
#include "io/series.hpp"
#include "io/signals.hpp"
#include "pattern/pattern.hpp"

namespace continuum {

namespace {

// Running sums over the samples of the averaging window.
struct Averages {
  double n = 0, psi2 = 0, psi2sq = 0, pmax = 0, pmaxsq = 0, mean = 0;
  static constexpr int size = 6;
  double* data() { return &n; }
};
static_assert(sizeof(Averages) == Averages::size * sizeof(double));

double sem(double sum, double sumsq, double n) {
  if (n < 2) return 0.0;
  const double m = sum / n, var = std::max(0.0, sumsq / n - m * m);
  return std::sqrt(var * n / (n - 1) / n);
}

enum EventFlags : unsigned { ev_profile = 1, ev_sample = 2, ev_end = 4 };

struct Event {
  double phase;  // fraction of the cycle, in (0, 1]
  unsigned flags;
  int profile_slot;  // phase slot of the profiles (j mod P)
};

}  // namespace

Simulation::Simulation(MPI_Comm comm, const core::Config& cfg)
    : m_comm(comm),
      m_cfg(cfg),
      m_scene(core::Scene::from_config(cfg)),
      m_rc(core::RunControl::from_config(cfg)),
      m_run(RunSettings::from_config(cfg, m_scene)) {
  m_solver = std::make_unique<Solver>(comm, m_run.solver);
  m_obs =
      std::make_unique<Observables>(*m_solver, m_scene, m_run.profile_phases, m_run.profile_dz, m_run.profile_height);
}

Simulation::~Simulation() = default;

std::vector<double> Simulation::read_initial_state(const std::vector<std::uint64_t>& shape, std::uint64_t first,
                                                   std::uint64_t count) const {
  const std::string& path = m_run.initial_state;
  const std::string where = "-cont_initial_state " + path;
  io::H5File f = io::open_model_checkpoint(m_comm, path, "continuum", where);
  if (!f.exists("/state")) throw core::Error(where + " holds no /state");
  if (f.shape("/state") != shape) {
    std::string dims;
    for (auto d : f.shape("/state")) dims += (dims.empty() ? "" : " x ") + std::to_string(d);
    throw core::Error(where + ": its state has " + dims + " values (nz x ny x nx x dof), this grid " +
                      std::to_string(shape[0]) + " x " + std::to_string(shape[1]) + " x " + std::to_string(shape[2]) +
                      " x " + std::to_string(shape[3]));
  }
  // Same cell counts are not enough: the box and the cell edges must be the same too.
  const core::Config stored = io::read_config(f, m_cfg);
  for (const char* name : {"lx", "ly", "cont_lateral", "cont_dx", "cont_dz", "cont_height"})
    if (stored.has(name) && stored.text(name) != m_cfg.text(name))
      throw core::Error(where + ": written with -" + name + " " + stored.text(name) + ", this run has " +
                        m_cfg.text(name));
  return f.read_range<double>("/state", first, count);
}

std::vector<double> Simulation::read_initial_md(std::uint64_t first, std::uint64_t count) const {
  const std::string& path = m_run.initial_md;
  const std::string where = "-cont_initial_md " + path;
  const io::MdSnapshot snap = io::read_md_snapshot(m_comm, path, m_cfg, where);
  std::vector<Grain> grains(snap.grains.size());
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const io::PlateFrameGrain& g = snap.grains[i];
    grains[i] = {g.x, g.y, g.z, g.vx, g.vy, g.vz};
  }
  const auto& st = m_run.solver;
  GrainGrid grid;
  grid.nx = st.cells[0];
  grid.ny = st.cells[1];
  grid.nz = st.cells[2];
  // The box over the columns (a laterally uniform run's one column stands for the whole plate area).
  grid.dx = m_scene.lx / st.cells[0];
  grid.dy = m_scene.ly / st.cells[1];
  grid.dz = st.model.spacing[2];
  grid.density_floor = st.model.density_floor;
  grid.temperature_floor = st.model.temperature_floor;
  grid.smoothing = m_run.initial_md_smoothing;
  grid.min_density = m_run.initial_md_min_density;
  try {
    return grain_state(grains, grid, first, count);
  } catch (const core::Error& e) {
    throw core::Error(where + ": " + e.what());
  }
}

RunSummary Simulation::run() {
  core::Stopwatch wall;
  Solver& solver = *m_solver;
  Observables& obs = *m_obs;
  const int rank = core::comm_rank(m_comm);
  const auto& st = m_run.solver;
  const std::vector<std::uint64_t> state_shape = {std::uint64_t(st.cells[2]), std::uint64_t(st.cells[1]),
                                                  std::uint64_t(st.cells[0]), std::uint64_t(ndof)};
  Vec nat = solver.create_natural();
  PetscInt lo = 0, hi = 0;
  core::check_petsc(VecGetOwnershipRange(nat, &lo, &hi), "VecGetOwnershipRange");
  // -cont_initial_state or -cont_initial_md is read (and checked) before anything is written.
  const bool from_state = m_rc.restart.empty() && (!m_run.initial_state.empty() || !m_run.initial_md.empty());
  std::vector<double> initial_state;  // this rank's range (empty where it owns no cell: branch on from_state)
  if (from_state && !m_run.initial_state.empty())
    initial_state = read_initial_state(state_shape, std::uint64_t(lo), std::uint64_t(hi - lo));
  else if (from_state)
    initial_state = read_initial_md(std::uint64_t(lo) / ndof, std::uint64_t(hi - lo) / ndof);
  core::create_output_dir(m_comm, m_rc.output);

  io::Checkpointer ckpt(m_comm, m_rc.checkpoint_dir(), "continuum", m_rc.checkpoint_keep);
  Averages avg;
  double mass0 = 0;
  long long mass0_count = 0;  // the initial mass in Solver::MassCount units (the target of restore_mass)
  double floor_removed = 0;   // mass the conservative floor took back from the layer so far
  long long cycle = 0;
  std::optional<io::Series> series;

  if (!m_rc.restart.empty()) {
    const io::CheckpointInfo info = ckpt.resolve(m_rc.restart);
    io::H5File f = io::open_checkpoint(m_comm, info, "continuum", m_cfg);
    cycle = info.counter;
    const auto u = f.read_range<double>("/state", std::uint64_t(lo), std::uint64_t(hi - lo));
    double* a = nullptr;
    core::check_petsc(VecGetArray(nat, &a), "VecGetArray");
    std::copy(u.begin(), u.end(), a);
    core::check_petsc(VecRestoreArray(nat, &a), "VecRestoreArray");
    solver.from_natural(nat);
    solver.set_time(f.attr_double("/checkpoint", "time"));
    solver.set_steps(f.attr_int("/checkpoint", "steps"));
    mass0 = f.attr_double("/checkpoint", "mass0");
    // Written since 2026-12-13; an older checkpoint conserves the mass it holds from here on.
    const bool has_count = f.has_attr("/checkpoint", "mass0_count");
    mass0_count = has_count ? f.attr_int("/checkpoint", "mass0_count") : solver.mass_count().all;
    if (f.has_attr("/checkpoint", "floor_mass_removed"))
      floor_removed = f.attr_double("/checkpoint", "floor_mass_removed");
    FloorReport fr;  // the global totals, kept by rank 0 (the others restart from zero)
    for (auto [sum, name] : {std::pair{&fr.mass_added, "floor_mass"}, std::pair{&fr.energy_added, "floor_energy"}}) {
      const std::string fixed = std::string(name) + "_fixed_hi";
      if (f.has_attr("/checkpoint", fixed)) {  // the exact sums, written since 2026-12-24
        const auto hi = f.attr_int("/checkpoint", fixed);
        const auto lo = f.attr_int("/checkpoint", std::string(name) + "_fixed_lo");
        const __int128 raw = (static_cast<__int128>(hi) << 64) | static_cast<__int128>(static_cast<std::uint64_t>(lo));
        sum->add_raw(raw, f.attr_double("/checkpoint", std::string(name) + "_fixed_magnitude"));
      } else {  // an older checkpoint: its double total (in units of the cell volume)
        sum->add(f.attr_double("/checkpoint", name) / st.cell_volume());
      }
    }
    fr.density_cells = f.attr_int("/checkpoint", "floor_density_cells");
    fr.temperature_cells = f.attr_int("/checkpoint", "floor_temperature_cells");
    fr.negative_cells = f.attr_int("/checkpoint", "negative_cells");
    if (f.has_attr("/checkpoint", "vacuum_negative_cells"))  // written since 2026-12-13
      fr.vacuum_negative_cells = f.attr_int("/checkpoint", "vacuum_negative_cells");
    if (f.has_attr("/checkpoint", "speed_cells"))  // written since 2026-12-24
      fr.speed_cells = f.attr_int("/checkpoint", "speed_cells");
    if (f.has_attr("/checkpoint", "speed_seen")) fr.speed_seen = f.attr_double("/checkpoint", "speed_seen");
    if (f.has_attr("/checkpoint", "runaway_terms")) fr.runaway_terms = f.attr_int("/checkpoint", "runaway_terms");
    solver.set_floors_local(rank == 0 ? fr : FloorReport{});
    if (f.has_attr("/checkpoint", "rejected_steps"))  // written since 2026-12-24
      solver.set_rejected_steps(f.attr_int("/checkpoint", "rejected_steps"));
    const auto av = f.read_all<double>("/averages");
    std::copy(av.begin(), av.end(), avg.data());
    const auto counts = f.read_all<std::uint64_t>("/policy_counts");
    for (std::size_t i = 0; i < counts.size() && i < solver.policy().counts().size(); ++i)
      solver.policy().counts()[i] = counts[i];
    obs.density_sum() = f.read_all<double>("/profile_sums/density");
    obs.nT_sum() = f.read_all<double>("/profile_sums/nT");
    obs.nuz_sum() = f.read_all<double>("/profile_sums/nuz");
    obs.zcm_sum() = f.read_all<double>("/profile_sums/zcm");
    obs.count() = f.read_all<double>("/profile_sums/count");
    // A restart that ends the transient later starts the averages (and the profiles) afresh.
    if (core::restart_discards_window(cycle, static_cast<long long>(avg.n), m_scene.transient_cycles,
                                      "transient_cycles")) {
      avg = Averages{};
      for (std::vector<double>* v : {&obs.density_sum(), &obs.nT_sum(), &obs.nuz_sum(), &obs.zcm_sum(), &obs.count()})
        std::fill(v->begin(), v->end(), 0.0);
    }
    const auto samples = static_cast<std::uint64_t>(f.attr_int("/checkpoint", "samples"));
    f.close();
    series.emplace(io::Series::reopen(m_comm, m_rc.results_path(), samples, "continuum", m_cfg));
    core::info(m_comm, "continuum: restarted from %s at cycle %lld, t = %.9g", info.path.c_str(), cycle, solver.time());
  } else if (from_state) {
    double* a = nullptr;
    core::check_petsc(VecGetArray(nat, &a), "VecGetArray");
    std::copy(initial_state.begin(), initial_state.end(), a);
    if (m_run.initial_state_noise > 0)
      perturb_columns(m_comm, std::span<double>(a, std::size_t(hi - lo)), std::uint64_t(lo),
                      std::uint64_t(st.cells[0]) * std::uint64_t(st.cells[1]), m_run.initial_state_noise, m_scene.seed);
    core::check_petsc(VecRestoreArray(nat, &a), "VecRestoreArray");
    solver.from_natural(nat);
    solver.set_time(0.0);
    mass0 = solver.totals().mass;
    mass0_count = solver.mass_count().all;
    series.emplace(io::Series::create(m_comm, m_rc.results_path(), "continuum", m_cfg));
    core::info(m_comm, "continuum: initial state from %s %s (t = 0, cycle 0%s)",
               m_run.initial_md.empty() ? "checkpoint" : "the grains of MD checkpoint",
               (m_run.initial_md.empty() ? m_run.initial_state : m_run.initial_md).c_str(),
               m_run.initial_state_noise > 0 ? ", columns perturbed" : "");
  } else {
    LayerSpec ls;
    ls.areal_density = m_scene.areal_density;
    ls.pour_fraction = m_scene.pour_fraction;
    ls.temperature = m_run.initial_temperature;
    ls.noise = m_run.initial_noise;
    ls.mode = m_run.initial_mode;
    ls.seed = m_scene.seed;
    ls.nx = st.cells[0];
    ls.ny = st.cells[1];
    ls.nz = st.cells[2];
    ls.dz = st.model.spacing[2];
    const InitialLayer layer(ls, st.model);
    solver.set_state([&](int i, int j, int k, double* U) { layer.cell(i, j, k, U); });
    solver.set_time(0.0);
    mass0 = solver.totals().mass;
    mass0_count = solver.mass_count().all;
    series.emplace(io::Series::create(m_comm, m_rc.results_path(), "continuum", m_cfg));
  }

  auto write_checkpoint = [&](long long counter) {
    solver.to_natural(nat);
    const FloorTotals fr = solver.floors_total();
    const auto floor_sums = solver.floor_sums_total();
    std::vector<std::uint64_t> counts(solver.policy().counts().begin(), solver.policy().counts().end());
    const std::uint64_t samples = series->samples();
    ckpt.write(counter, m_cfg, [&](io::H5File& f) {
      const double* a = nullptr;
      core::check_petsc(VecGetArrayRead(nat, &a), "VecGetArrayRead");
      f.write_range<double>("/state", std::span<const double>(a, std::size_t(hi - lo)), state_shape, std::uint64_t(lo));
      core::check_petsc(VecRestoreArrayRead(nat, &a), "VecRestoreArrayRead");
      f.set_attr("/checkpoint", "time", solver.time());
      f.set_attr("/checkpoint", "steps", solver.steps());
      f.set_attr("/checkpoint", "samples", static_cast<long long>(samples));
      f.set_attr("/checkpoint", "mass0", mass0);
      f.set_attr("/checkpoint", "mass0_count", mass0_count);
      f.set_attr("/checkpoint", "floor_mass_removed", floor_removed);
      f.set_attr("/checkpoint", "floor_mass", fr.mass_added);
      f.set_attr("/checkpoint", "floor_energy", fr.energy_added);
      for (int i = 0; i < 2; ++i) {  // the exact sums (per unit cell volume), for an exact restart
        const std::string name = i == 0 ? "floor_mass" : "floor_energy";
        const __int128 raw = floor_sums[i].raw();
        f.set_attr("/checkpoint", name + "_fixed_hi", static_cast<long long>(raw >> 64));
        f.set_attr("/checkpoint", name + "_fixed_lo", static_cast<long long>(static_cast<std::uint64_t>(raw)));
        f.set_attr("/checkpoint", name + "_fixed_magnitude", floor_sums[i].magnitude());
      }
      f.set_attr("/checkpoint", "floor_density_cells", fr.density_cells);
      f.set_attr("/checkpoint", "floor_temperature_cells", fr.temperature_cells);
      f.set_attr("/checkpoint", "negative_cells", fr.negative_cells);
      f.set_attr("/checkpoint", "vacuum_negative_cells", fr.vacuum_negative_cells);
      f.set_attr("/checkpoint", "speed_cells", fr.speed_cells);
      f.set_attr("/checkpoint", "speed_seen", fr.speed_seen);
      f.set_attr("/checkpoint", "runaway_terms", fr.runaway_terms);
      f.set_attr("/checkpoint", "rejected_steps", solver.rejected_steps());
      f.write_all<double>("/averages", std::span<const double>(avg.data(), Averages::size), {Averages::size});
      f.write_all<std::uint64_t>("/policy_counts", std::span<const std::uint64_t>(counts), {counts.size()});
      f.create_group("/profile_sums");
      const std::uint64_t P = std::uint64_t(obs.phases()), Z = std::uint64_t(obs.bins());
      f.write_all<double>("/profile_sums/density", std::span<const double>(obs.density_sum()), {P, Z});
      f.write_all<double>("/profile_sums/nT", std::span<const double>(obs.nT_sum()), {P, Z});
      f.write_all<double>("/profile_sums/nuz", std::span<const double>(obs.nuz_sum()), {P, Z});
      f.write_all<double>("/profile_sums/zcm", std::span<const double>(obs.zcm_sum()), {P});
      f.write_all<double>("/profile_sums/count", std::span<const double>(obs.count()), {P});
    });
    series->flush();
  };

  const long long total = m_scene.transient_cycles + m_scene.average_cycles;
  const long long steps_at_start = solver.steps();
  const double period = m_scene.period;
  const double sample_phase = m_scene.sample_phase == 0 ? 1.0 : m_scene.sample_phase;
  io::SignalWatch watch;
  core::Progress progress(m_comm, "cycle", double(total), double(cycle), m_rc.progress_interval);
  RunSummary summary;
  const bool uniform = m_run.lateral == Lateral::uniform;
  std::unique_ptr<FieldWriter> fields;
  if (m_run.fields_every > 0) fields = std::make_unique<FieldWriter>(m_comm, m_rc.output + "/fields", m_cfg);

  for (; cycle < total; ++cycle) {
    const bool averaging = cycle >= m_scene.transient_cycles;
    std::vector<Event> events;
    auto add = [&](double phase, unsigned flag, int slot) {
      for (auto& e : events)
        if (e.phase == phase) {
          e.flags |= flag;
          if (flag == ev_profile) e.profile_slot = slot;
          return;
        }
      events.push_back({phase, flag, slot});
    };
    if (m_run.profiles && averaging)
      for (int j = 1; j <= obs.phases(); ++j)
        add(j == obs.phases() ? 1.0 : double(j) / obs.phases(), ev_profile, j % obs.phases());
    add(sample_phase, ev_sample, 0);
    add(1.0, ev_end, 0);
    std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.phase < b.phase; });

    const long long steps0 = solver.steps();
    double dt_min = 1e300, nu_max = 0;
    int lid_top = 0;  // the highest lid plane of the cycle (the ceiling's when there is none)
    for (const Event& ev : events) {
      const double t_event = (double(cycle) + ev.phase) * period;
      const Limit kind = (ev.flags & ev_end) ? Limit::cycle_end : Limit::sample;
      while (solver.time() < t_event) {
        StepChoice c;
        try {
          c = solver.step(t_event, kind);
        } catch (const core::Error& e) {
          // A collapse of the step (or a NaN) is collective: keep the state that caused it for diagnosis.
          if (e.collective()) {
            FieldWriter(m_comm, m_rc.output + "/fields", m_cfg).write(solver, m_scene, 999999999);
            core::info(m_comm, "continuum: state at the failure written to %s/fields/fields-999999999.h5",
                       m_rc.output.c_str());
          }
          throw;
        }
        if (c.limit != Limit::sample && c.limit != Limit::cycle_end) dt_min = std::min(dt_min, c.dt);
        nu_max = std::max(nu_max, solver.last_rates().nu_max);
        lid_top = std::max(lid_top, solver.lid());
      }
      if ((ev.flags & ev_end) && m_run.floor_conserve) floor_removed += solver.restore_mass(mass0_count);
      const double t = solver.time();
      if (ev.flags & ev_profile) obs.accumulate_profiles(solver, ev.profile_slot, t);
      if (ev.flags & ev_sample) {
        const pattern::Field2D z = obs.zcm_field(solver, t);
        double a[6] = {0, 0, 0, 0, 0, 0};  // mean, psi2, pmax, wavelength, wavelength_x, layer zcm
        if (rank == 0) {
          if (uniform) {
            a[0] = z.data[0];
            a[2] = a[3] = a[4] = std::nan("");
          } else {
            const pattern::Analysis an = pattern::analyze(z);
            a[0] = an.mean;
            a[1] = an.psi2;
            a[2] = an.pmax;
            a[3] = an.wavelength;
            a[4] = an.wavelength_x;
          }
        }
        MPI_Bcast(a, 6, MPI_DOUBLE, 0, m_comm);
        const Totals tot = solver.totals();
        const FloorTotals fr = solver.floors_total();
        const double label = double(cycle) + ev.phase;
        series->append({{"cycle", label},
                        {"time", t},
                        {"psi2", a[1]},
                        {"pmax", a[2]},
                        {"mean", a[0]},
                        {"wavelength", a[3]},
                        {"wavelength_x", a[4]},
                        {"steps", double(solver.steps() - steps0)},
                        {"dt_min", dt_min},
                        {"nu_max", nu_max},
                        {"lid", lid_top * st.model.spacing[2]},
                        {"mass_drift", (tot.mass - mass0) / mass0},
                        {"floor_mass", fr.mass_added / mass0},
                        {"floor_mass_removed", floor_removed / mass0},
                        {"negative_cells", double(fr.negative_cells)},
                        {"vacuum_negative_cells", double(fr.vacuum_negative_cells)},
                        {"speed_cells", double(fr.speed_cells)},
                        {"rejected_steps", double(solver.rejected_steps())}});
        if (m_run.zcm_every > 0 && static_cast<long long>(std::floor(label + 1e-9)) % m_run.zcm_every == 0) {
          const std::size_t rows = rank == 0 ? z.data.size() : 0;
          const std::string ds = series->write_field("zcm", std::uint64_t(std::floor(label + 1e-9)),
                                                     std::span<const double>(z.data.data(), rows),
                                                     {std::uint64_t(st.cells[1]), std::uint64_t(st.cells[0])}, 0);
          series->file().set_attr(ds, "time", t);
          series->file().set_attr(ds, "cycle", label);
        }
        if (averaging) {
          avg.n += 1;
          avg.psi2 += a[1];
          avg.psi2sq += a[1] * a[1];
          avg.pmax += uniform ? 0.0 : a[2];
          avg.pmaxsq += uniform ? 0.0 : a[2] * a[2];
          avg.mean += a[0];
        }
      }
    }
    const long long done = cycle + 1;
    char extra[256];
    std::snprintf(extra, sizeof extra, "steps %lld  dt_min %.2e  nu_max %.3f  lid %.1f  [%s]", solver.steps() - steps0,
                  dt_min, nu_max, lid_top * st.model.spacing[2], solver.policy().summary().c_str());
    progress.update(double(done), solver.time(), extra);
    if (fields && done % m_run.fields_every == 0) fields->write(solver, m_scene, done);
    const io::SignalRequest req = watch.poll(m_comm);
    const bool due = m_run.checkpoint_every > 0 && done % m_run.checkpoint_every == 0;
    if ((due || req.checkpoint) && done < total) write_checkpoint(done);
    if (req.stop && done < total) {
      summary.stopped = true;
      core::info(m_comm, "continuum: stopped by signal after cycle %lld (checkpoint written)", done);
      ++cycle;
      break;
    }
  }

  summary.cycles = cycle;
  summary.steps = solver.steps();
  summary.samples_averaged = static_cast<long long>(avg.n);
  if (avg.n > 0) {
    summary.psi2_mean = avg.psi2 / avg.n;
    summary.psi2_sem = sem(avg.psi2, avg.psi2sq, avg.n);
    summary.pmax_mean = avg.pmax / avg.n;
    summary.pmax_sem = sem(avg.pmax, avg.pmaxsq, avg.n);
    summary.zcm_mean = avg.mean / avg.n;
  }
  if (!summary.stopped) {
    write_checkpoint(cycle);  // the end state: a later run may extend it (-restart latest, more cycles)
    series->summary("psi2_mean", summary.psi2_mean);
    series->summary("psi2_sem", summary.psi2_sem);
    series->summary("pmax_mean", uniform ? std::nan("") : summary.pmax_mean);
    series->summary("pmax_sem", uniform ? std::nan("") : summary.pmax_sem);
    series->summary("mean_mean", summary.zcm_mean);
    series->summary("samples", double(summary.samples_averaged));
    series->summary("steps", double(summary.steps));
    series->summary("stages", double(stages_of(m_run.solver.scheme, m_run.solver.stages)));  // as run
    series->summary("cfl", m_run.solver.cfl);  // the resolved C (-cont_cfl 0: 0.8 x the SSP coefficient)
    // The active height: the fraction of the planes this run's steps computed, and the highest lid.
    const long long run_steps = solver.steps() - steps_at_start;
    series->summary("active_fraction",
                    run_steps > 0 ? double(solver.lid_plane_steps()) / (double(run_steps) * double(st.cells[2])) : 1.0);
    series->summary("lid_max", solver.lid_max() * st.model.spacing[2]);
    const FloorTotals fr = solver.floors_total();
    series->summary("floor_mass", fr.mass_added / mass0);
    series->summary("floor_mass_removed", floor_removed / mass0);
    series->summary("floor_energy", fr.energy_added);
    series->summary("rejected_steps", double(solver.rejected_steps()));
    series->summary("speed_cells", double(fr.speed_cells));
    series->summary("speed_seen", fr.speed_seen);
    series->summary("floor_runaway_terms", double(fr.runaway_terms));
    char line[512];
    std::snprintf(line, sizeof line,
                  "continuum gamma %.4g f* %.4g %gx%g: <psi^2> = %.6g +- %.2g, P_max = %.4g +- %.2g, <z_cm> = %.5g "
                  "over %lld cycles; %lld steps [%s]",
                  m_scene.gamma, m_scene.fstar, m_scene.lx, m_scene.ly, summary.psi2_mean, summary.psi2_sem,
                  summary.pmax_mean, summary.pmax_sem, summary.zcm_mean, summary.samples_averaged, summary.steps,
                  solver.policy().summary().c_str());
    series->summary("line", std::string(line));
    if (m_run.profiles) {
      std::vector<double> den, T, uz, zcm;
      obs.averages(den, T, uz, zcm);
      auto& f = series->file();
      f.create_group("/profiles");
      const std::uint64_t P = std::uint64_t(obs.phases()), Z = std::uint64_t(obs.bins());
      std::vector<double> phase(P), zc(Z);
      for (std::uint64_t p = 0; p < P; ++p) phase[p] = double(p) / double(P);
      for (std::uint64_t b = 0; b < Z; ++b) zc[b] = (b + 0.5) * obs.bin_dz();
      f.write_all<double>("/profiles/phase", std::span<const double>(phase), {P});
      f.write_all<double>("/profiles/z", std::span<const double>(zc), {Z});
      f.write_all<double>("/profiles/density", std::span<const double>(den), {P, Z});
      f.write_all<double>("/profiles/temperature", std::span<const double>(T), {P, Z});
      f.write_all<double>("/profiles/velocity_z", std::span<const double>(uz), {P, Z});
      f.write_all<double>("/profiles/zcm", std::span<const double>(zcm), {P});
      const double cycles_acc = rank == 0 && !obs.count().empty() ? obs.count()[0] : 0.0;
      double c_all = cycles_acc;
      MPI_Bcast(&c_all, 1, MPI_DOUBLE, 0, m_comm);
      f.set_attr("/profiles", "cycles", static_cast<long long>(c_all));
      f.set_attr("/profiles", "profile_dz", obs.bin_dz());
    }
    core::info(m_comm, "%s", line);
  }
  series->close();
  VecDestroy(&nat);
  summary.wall_seconds = wall.seconds();
  return summary;
}

}  // namespace continuum
