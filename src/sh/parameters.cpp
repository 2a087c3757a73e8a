#include "sh/parameters.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/run_control.hpp"
#include "core/scene.hpp"
#include "core/units.hpp"
#include "pattern/pattern.hpp"

namespace sh {

using core::Range;

const core::ParamTable& param_table() {
  static const core::ParamTable t = [] {
    core::ParamTable p("stochastic Swift-Hohenberg (SH length units: critical wavelength 2 pi)", "sh_");
    p.integer("nx", 42, "1", "grid points along x (even)", Range::closed(2, 1 << 16))
        .integer("ny", 42, "1", "grid points along y (even)", Range::closed(2, 1 << 16))
        .choice("box", "wavelengths", {"wavelengths", "dx"},
                "grid spacing: 'wavelengths' = sh_wavelengths critical wavelengths across x (dx = 2 pi "
                "sh_wavelengths/sh_nx), 'dx' = the spacing sh_dx")
        .real("wavelengths", 2, "1", "critical wavelengths 2 pi across the box along x (sh_box wavelengths)",
              Range::left_open(0, 1e5))
        .real("dx", 0.29, "SH length", "grid spacing dx = dy (sh_box dx; the paper's value is 0.29)",
              Range::left_open(0, 100))
        .real("dt", 0.5, "SH time", "time step", Range::left_open(0, 100))
        .real("eps", 0.0, "1", "bifurcation parameter epsilon", Range::closed(-10, 10))
        .real("noise", 1.2e-2, "1", "noise strength F, <eta eta> = 2 F delta(x - x') delta(t - t')",
              Range::closed(0, 100))
        .choice("scheme", "etd1", {"etd1", "etd2", "semi_implicit"},
                "time integrator: exact linear part + OU noise (etd1, etd2) or linear-implicit Euler")
        .choice("noise_generator", "philox4x32_bm", {"philox4x32_bm", "philox4x32", "philox4x64"},
                "normals of the noise: Philox4x32-10 words through a table-free single-precision Box-Muller "
                "(philox4x32_bm, the fastest); the same words through a block (SIMD) ziggurat, 32 bits per "
                "normal (philox4x32, the default until 2026-12-24); or the original Philox4x64-10, 64 bits per "
                "normal (other realisations, same statistics)")
        .boolean("dealias", false, "2/3-rule truncation of the cubic term (a check; the paper has none)")
        .integer("transient_steps", 8000, "steps", "steps before averaging starts", Range::closed(0, 1e12))
        .restartable()
        .integer("average_steps", 2000, "steps", "steps averaged after the transient", Range::closed(0, 1e12))
        .restartable()
        .integer("sample_every", 10, "steps",
                 "steps between rows of the results series (the averages use every step after the transient)",
                 Range::closed(1, 1e12))
        .choice("initial", "random", {"random", "stripes"},
                "initial condition: white noise of rms sh_init_amplitude, or stripes "
                "sh_init_amplitude cos(kx x) along x")
        .real("init_amplitude", 0.01, "1", "amplitude of the initial condition", Range::nonnegative())
        .integer("init_mode", 0, "1", "stripes: kx index m (kx = 2 pi m/lx; 0 = the index nearest k = 1)",
                 Range::closed(0, 1 << 15))
        .integer("field_every", 0, "steps", "steps between psi fields in the results (0: the final one only)",
                 Range::closed(0, 1e12))
        .restartable()
        .integer("checkpoint_every", 0, "steps", "steps between checkpoints (0: only on signals, stop and end)",
                 Range::closed(0, 1e12))
        .restartable()
        .integer("stop_at", 0, "steps", "end this invocation after this step with a checkpoint (0: run to the end)",
                 Range::closed(0, 1e12))
        .restartable();
    return p;
  }();
  return t;
}

std::vector<const core::ParamTable*> tables() {
  return {&core::scene_table(), &core::run_table(), &pattern::param_table(), &param_table()};
}

Grid grid_from_config(const core::Config& cfg) {
  Grid g;
  g.nx = int(cfg.integer("sh_nx"));
  g.ny = int(cfg.integer("sh_ny"));
  if (g.nx % 2) throw core::Error("option -sh_nx = " + std::to_string(g.nx) + ": must be even");
  if (g.ny % 2) throw core::Error("option -sh_ny = " + std::to_string(g.ny) + ": must be even");
  const double dx =
      cfg.text("sh_box") == "dx" ? cfg.real("sh_dx") : 2 * core::pi * cfg.real("sh_wavelengths") / double(g.nx);
  g.lx = dx * g.nx;
  g.ly = dx * g.ny;
  return g;
}

RunSettings RunSettings::from_config(const core::Config& cfg) {
  RunSettings r;
  SolverSettings& s = r.solver;
  s.grid = grid_from_config(cfg);
  s.eps = cfg.real("sh_eps");
  s.noise = cfg.real("sh_noise");
  s.dt = cfg.real("sh_dt");
  s.scheme = parse_scheme(cfg.text("sh_scheme"));
  s.dealias = cfg.boolean("sh_dealias");
  s.noise_generator = parse_noise_generator(cfg.text("sh_noise_generator"));
  s.seed = static_cast<std::uint64_t>(cfg.integer("seed"));
  r.transient_steps = cfg.integer("sh_transient_steps");
  r.average_steps = cfg.integer("sh_average_steps");
  r.sample_every = cfg.integer("sh_sample_every");
  r.field_every = cfg.integer("sh_field_every");
  r.checkpoint_every = cfg.integer("sh_checkpoint_every");
  r.stop_at = cfg.integer("sh_stop_at");
  r.initial = cfg.text("sh_initial") == "stripes" ? Initial::stripes : Initial::random;
  r.init_amplitude = cfg.real("sh_init_amplitude");
  r.init_mode = int(cfg.integer("sh_init_mode"));
  if (r.init_mode == 0) r.init_mode = std::max(1, int(std::lround(s.grid.lx / (2 * core::pi))));
  if (2 * r.init_mode > s.grid.nx)
    throw core::Error("option -sh_init_mode = " + std::to_string(r.init_mode) + ": beyond the Nyquist index " +
                      std::to_string(s.grid.nx / 2));
  if (r.total_steps() < 1) throw core::Error("options -sh_transient_steps + -sh_average_steps: no step to run");
  if (r.stop_at > r.total_steps())
    throw core::Error("option -sh_stop_at = " + std::to_string(r.stop_at) + " is beyond the end of the run (" +
                      std::to_string(r.total_steps()) + " steps)");
  return r;
}

}  // namespace sh
