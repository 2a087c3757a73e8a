// shaker-continuum: Navier-Stokes-order granular hydrodynamics (Jenkins & Richman, Phys. Fluids 28,
// 3485 (1985)) of a layer of smooth inelastic hard spheres on a vertically oscillating plate, as in
// Bougie, Moon, Swift & Swinney, PRE 66, 051301 (2002) and Bougie, Kreft, Swift & Swinney, PRE 71,
// 021301 (2005) (the seed paper, §II.B). Units sigma = m = g = 1.
//
// Solved in the frame of the plate, between the plate (z = 0) and a ceiling -cont_height above it:
//   d_t n + div(n u) = 0
//   d_t (n u) + div(n u u + p I - tau) = -n g_eff(t) z,       g_eff = g [1 - Gamma sin(omega t)]
//   d_t E + div((E + p) u - tau.u + q) = -g_eff n u_z - gamma, E = n (|u|^2/2 + 3T/2)
// with p = nT[1 + 2(1+e)G], tau = mu (grad u + grad u^T) + (lambda - 2mu/3)(div u) I, q = -kappa grad T,
// gamma = (12/sqrt(pi))(1-e^2) n T^{3/2} G, G = nu g0(nu) (Torquato's g0); physics.md §A.
// Cell-centred finite volumes, second order in space (central fluxes; Rusanov/MUSCL options), explicit
// time stepping with PETSc TS (forward Euler or SSP Runge-Kutta), the step the minimum of named limits.
// Periodic in x and y; -cont_lateral uniform solves one laterally uniform column (1-D).
//
// Sample runs (also the tests continuum.main.* and the README's main job):
//   mpiexec -n 2 shaker-continuum -options_file_yaml scenes/demo-small.yaml -output out/cont-demo
//   shaker-continuum -options_file_yaml scenes/paper-uniform-profiles.yaml -output out/cont-uniform
//   shaker-continuum -options_file_yaml scenes/paper-42-gamma2.2.yaml -output out/cont-42 -restart latest
// Outputs (docs/formats.md, docs/continuum.md): <output>/results.h5 (series, z_cm fields, summary,
// profiles), <output>/checkpoints/continuum-<cycle>.h5, <output>/fields/*.h5 + .xmf.
#include <string>
#include <vector>

#include "continuum/options.hpp"
#include "continuum/simulation.hpp"
#include "core/app.hpp"
#include "core/log.hpp"
#include "core/parameters.hpp"
#include "core/run_control.hpp"
#include "core/scene.hpp"
#include "core/version.hpp"
#include "io/provenance.hpp"

static const char help[] =
    "shaker-continuum: granular hydrodynamics of an oscillated layer (PETSc DMDA/TS). Options: the scene, run\n"
    "control and -cont_* (listed below); PETSc's own -ts_*, -da_*, -log_view remain usable.\n";

int main(int argc, char** argv) {
  io::set_command_line(argc, argv);
  return core::run_main(argc, argv, help, [](MPI_Comm comm) {
    const core::ParamTable* tables[] = {&core::scene_table(), &core::run_table(), &continuum::options_table()};
    const core::Config cfg = core::read_config(comm, tables);
    if (core::help_requested()) return 0;
    continuum::Simulation sim(comm, cfg);  // creates the DMDA and TS, which read their own options
    std::vector<std::string> foreign;
    for (const auto& p : core::model_prefixes())
      if (p != "cont_") foreign.push_back(p);
    core::reject_unknown_options(foreign);  // before anything is written
    core::info(comm,
               "shaker-continuum %s: %d x %d x %d cells (dx %g, dz %g), %s (%d stages, C = %g), %s flux, %d rank(s)",
               core::code_version(), sim.settings().nx, sim.settings().ny, sim.settings().nz, sim.settings().dx,
               sim.settings().solver.model.spacing[2], continuum::scheme_name(sim.settings().solver.scheme),
               continuum::stages_of(sim.settings().solver.scheme, sim.settings().solver.stages),
               sim.settings().solver.cfl, cfg.text("cont_flux").c_str(), core::comm_size(comm));
    const auto s = sim.run();
    core::info(comm, "continuum: %lld cycles, %lld steps in %s", s.cycles, s.steps,
               core::format_duration(s.wall_seconds).c_str());
    return 0;
  });
}
