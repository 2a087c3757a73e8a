#include "continuum/options.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"

namespace continuum {

using core::Range;

const core::ParamTable& options_table() {
  static const core::ParamTable t = [] {
    core::ParamTable c("continuum model (Jenkins-Richman hydrodynamics, frame of the plate)", "cont_");
    c.choice("lateral", "resolved", {"resolved", "uniform"},
             "horizontal structure: resolved (3-D grid of dx x dx columns) or uniform (one 1-D column: the "
             "laterally uniform layer)")
        .real("dx", 2, "sigma", "horizontal cell edge dx = dy (= the z_cm bin; must divide lx and ly)",
              Range::left_open(0, 1e3))
        .real("dz", 0.25, "sigma", "vertical cell edge (must divide -cont_height)", Range::left_open(0, 10))
        .real("height", 80, "sigma", "ceiling height above the plate (the ceiling moves with the plate)",
              Range::left_open(0, 1e4))
        .real("nu_c", 0.64, "1", "random close packing: pole of Torquato's g0", Range::left_open(0.5, 0.7405))
        .real("nu_f", 0.49, "1", "freezing fraction: end of Carnahan-Starling in g0", Range::left_open(0.3, 0.6))
        .real("nu_max", 0.63, "1", "g0 is evaluated at min(nu, nu_max) (clipping of the dense layer); < nu_c",
              Range::left_open(0.3, 0.7405))
        .real("transport_scale", 1.0, "1",
              "mu, lambda, kappa times this factor (sensitivity to (1+e)-dependent transport coefficients; 1: off)",
              Range::left_open(0, 10))
        .real("nu_transport", 1.0, "1",
              "mu, lambda, kappa take G at min(nu, nu_transport) (dense-transport sensitivity study; 1: off)",
              Range::left_open(0.1, 1))
        .real("contact_pressure", 0, "m g / sigma^2",
              "contact pressure of the dense layer, p_c = P (nu - nu_s)^2 / (nu_c - nu)^5 above "
              "-cont_contact_nu (Johnson-Jackson form; an elastic stress: it does not heat); 0: off",
              Range::nonnegative(1e6))
        .real("contact_nu", 0.5, "1", "-cont_contact_pressure: solid fraction nu_s where the contact pressure begins",
              Range::left_open(0.3, 0.7405))
        .boolean("contact_upwind", false,
                 "-cont_contact_pressure: its sound speed also in the upwind fluxes' wave speed (more dissipation in "
                 "the dense layer; a diagnostic)")
        .choice("restitution_law", "constant", {"constant", "bizon_thermal"},
                "restitution in p and the cooling: constant (-restitution, the paper's model) or bizon_thermal (the "
                "MD's law e(v) = 1 - (1 - e0) v^{3/4} below sqrt(g sigma) averaged over the collisions at each "
                "cell's T; an extension, ~1.6x the cost per step)")
        .choice("bc_tangential", "free_slip", {"free_slip", "no_slip"}, "tangential velocity at plate and ceiling")
        .choice("bc_plate", "adiabatic", {"adiabatic", "inelastic", "thermal"},
                "energy condition at the plate: zero heat flux, inelastic-wall loss, or fixed temperature")
        .choice("bc_ceiling", "adiabatic", {"adiabatic", "inelastic", "thermal"}, "energy condition at the ceiling")
        .real("wall_restitution", 0.7, "1", "restitution e_w of an inelastic wall", Range::closed(0, 1))
        .real("wall_temperature", 1.0, "m g sigma", "temperature of a thermal wall", Range::left_open(0, 1e4))
        .real("density_floor", 1e-9, "1/sigma^3", "density floor n_floor (dilute region)", Range::left_open(0, 0.1))
        .real("active_threshold", 10, "n_floor",
              "active height: only the planes up to -cont_active_margin above the highest cell with n above this "
              "many density floors are computed (a lid there, adiabatic; the near vacuum above keeps its state); "
              "0: every plane up to the ceiling; else > 1",
              Range::nonnegative(1e12))
        .real("active_margin", 4, "sigma",
              "height of the lid above the highest cell with n > -cont_active_threshold x -cont_density_floor",
              Range::nonnegative(1e4))
        .boolean("floor_conserve", true,
                 "remove the mass the density floor adds from the cells with n >= 10 n_floor at every cycle's end "
                 "(n, n u, E scaled by one factor): the layer's mass stays the initial one")
        .real("temperature_floor", 1e-6, "m g sigma", "temperature floor T_floor", Range::left_open(0, 1))
        .real("temperature_max", 50, "m g sigma", "temperature ceiling T_max (clipped after each step); 0: none",
              Range::nonnegative(1e8))
        .real("speed_max", 0, "sqrt(g sigma)",
              "speed ceiling u_max: a cell faster after a step is slowed to it, its internal energy kept (the "
              "near vacuum's ejecta); 0: none",
              Range::nonnegative(1e8))
        .real("diffusivity_max", 3, "sigma sqrt(g sigma)",
              "cap on mu/n, lambda/n and kappa/(3n/2) (dilute region); 0 switches it off", Range::nonnegative(1e6))
        .choice("flux", "muscl_z", {"central", "rusanov", "muscl", "muscl_z"},
                "inviscid face flux: central, Rusanov (1st order), MUSCL-Rusanov (2nd order, limited), muscl_z "
                "(MUSCL-Rusanov across z faces, central across x and y faces)")
        .real("lateral_dissipation", 1.0 / 32.0, "1",
              "-cont_flux muscl_z: fourth-difference dissipation on x, y faces (damps odd-even modes); 0: none",
              Range::closed(0, 1))
        .real("lateral_shock", 0.5, "1",
              "-cont_flux muscl_z: second-difference dissipation on x, y faces, k2 times the density sensor "
              "|n+ - 2n + n-| / (n+ + 2n + n-) (a stripe's steep free surface; 0.5: Rusanov there); 0: none",
              Range::closed(0, 1))
        .choice("limiter", "mc", {"minmod", "mc", "van_leer", "none"},
                "slope limiter of -cont_flux muscl (none: unlimited central slopes)")
        .choice("gravity_work", "cell", {"cell", "face"},
                "work of gravity in the energy equation: cell (-g n u_z of the cell) or face (-g times the mean "
                "mass flux of the cell's z faces: total energy with n g z conserved to round-off)")
        .boolean("hydrostatic_reconstruction", false,
                 "well-balanced z faces of the MUSCL fluxes: pressure reconstructed as the discrete hydrostatic "
                 "profile plus limited deviations, density from it (a layer at rest stays at rest)")
        .choice("scheme", "ssp3", {"euler", "ssp2", "ssp3"},
                "explicit time scheme: forward Euler (the paper's first order), SSP RK(s,2) (s = 2: Heun), "
                "SSP RK(n^2,3) (9 stages unless -cont_stages says otherwise)")
        .integer("stages", 0, "1",
                 "stages of the SSP scheme (0: the scheme's own, ssp2 2 = Heun, ssp3 9): ssp2 takes s >= 2 "
                 "(SSP coefficient s - 1, so C up to 0.8 (s - 1)), ssp3 a square n^2 >= 4 (coefficient n^2 - n)",
                 Range::closed(0, 100))
        .real("cfl", 0, "1",
              "factor C of the advective, viscous and conductive step limits; 0: 0.8 times the scheme's SSP "
              "coefficient (euler, ssp2 with 2 stages: 0.8; ssp3 with 9 stages: 4.8, with 4: 1.6; see "
              "-cont_stages)",
              Range::closed(0, 100))
        .real("cooling_fraction", 0.2, "1", "largest fraction of T the cooling may remove in one step",
              Range::left_open(0, 10))
        .real("dt_max", 0.05, "sqrt(sigma/g)", "largest time step", Range::left_open(0, 1e3))
        .real("dt_floor", 1e-7, "sqrt(sigma/g)", "a physical step below this is a collapse: the run stops",
              Range::nonnegative(1))
        .integer("step_retries", 8, "1",
                 "a step that leaves a cell with a non-finite value or a solid fraction above 1 is redone at half "
                 "the step, up to this many times (then the run stops; a restart may raise it); 0: never",
                 Range::closed(0, 60))
        .restartable()
        .real("initial_temperature", 0.1, "m g sigma", "temperature of the initial slab", Range::left_open(0, 100))
        .real("initial_noise", 0.01, "1", "relative amplitude of the initial column-density perturbation",
              Range::closed(0, 0.5))
        .integer("initial_mode", 0, "1",
                 "initial perturbation: 0 random per column (from -seed); m >= 1 the single lateral mode "
                 "cos(2 pi m x / L_x), for growth rates of one wavelength L_x/m",
                 Range::closed(0, 100000))
        .text("initial_state", "",
              "start from the state held by this continuum checkpoint (same box and grid; other options may "
              "differ: continuation, hysteresis) at t = 0 instead of the slab; empty: the slab (not read on restart)")
        .restartable()
        .text("initial_md", "",
              "start at t = 0 from the grains of this MD checkpoint (same lx, ly; taken at a cycle boundary, so at "
              "the plate phase of t = 0), deposited on the grid in the plate frame (docs/continuum.md \"From the "
              "MD's state\"); empty: none (not read on restart)")
        .restartable()
        .real("initial_md_smoothing", 0.35, "sigma",
              "standard deviation of the vertical filter on the -cont_initial_md state (mass, momentum and energy "
              "alike: the packing's layers are below the continuum's scale); 0: none (not used on restart)",
              Range::closed(0, 5))
        .restartable()
        .real("initial_md_min_density", 0, "sigma^-3",
              "the -cont_initial_md state's detached mass: each column's layer ends below its first cell holding "
              "fewer grains per unit volume, and the mass, momentum and energy above (sphere edges, filter tails, "
              "lone grains above the layer) go into the layer's top cell; 0: none (not used on restart)",
              Range::closed(0, 0.1))
        .restartable()
        .real("initial_state_noise", 0, "1",
              "relative amplitude of a random column perturbation of the -cont_initial_state or -cont_initial_md "
              "state (each column's n, n u, E scaled by one factor: u and T kept, the total mass kept; from -seed), "
              "to break the state's symmetry in a continuation; 0: the state as stored (not used on restart)",
              Range::right_open(0, 0.5))
        .restartable()
        .boolean("profiles", false, "accumulate vertical profiles n(z), T(z), u_z(z), z_cm at -cont_profile_phases")
        .integer("profile_phases", 8, "1", "phases per cycle of the profiles (0, 1/P, ...)", Range::closed(1, 1000))
        .real("profile_dz", 0.5, "sigma", "lab-frame bin of the profiles", Range::left_open(0, 100))
        .real("profile_height", 40, "sigma", "lab-frame extent of the profiles, from z = 0", Range::left_open(0, 1e4))
        .integer("zcm_every", 1, "cycles", "cycles between z_cm(x, y) fields in the results file (0: none)",
                 Range::closed(0, 1e9))
        .restartable()
        .integer("fields_every", 0, "cycles", "cycles between 3-D field snapshots (fields.h5 + XDMF; 0: none)",
                 Range::closed(0, 1e9))
        .restartable()
        .integer("checkpoint_every", 50, "cycles", "cycles between checkpoints (0: only at the end and on signals)",
                 Range::closed(0, 1e9))
        .restartable();
    return c;
  }();
  return t;
}

namespace {

int whole(double l, double d, const char* what, const char* by) {
  const double q = l / d;
  const double r = std::round(q);
  if (r < 1 || std::fabs(q - r) > 1e-9 * q)
    throw core::Error(std::string("option -") + by + " = " + std::to_string(d) + " does not divide -" + what + " = " +
                      std::to_string(l) + " into whole cells");
  return static_cast<int>(r);
}

ThermalBC thermal(const std::string& s) {
  if (s == "inelastic") return ThermalBC::inelastic;
  if (s == "thermal") return ThermalBC::thermal;
  return ThermalBC::adiabatic;
}

}  // namespace

RunSettings RunSettings::from_config(const core::Config& c, const core::Scene& scene) {
  RunSettings r;
  r.lateral = c.text("cont_lateral") == "uniform" ? Lateral::uniform : Lateral::resolved;
  r.dx = c.real("cont_dx");
  r.height = c.real("cont_height");
  const double dz = c.real("cont_dz");
  r.nz = whole(r.height, dz, "cont_height", "cont_dz");
  if (r.lateral == Lateral::resolved) {
    r.nx = whole(scene.lx, r.dx, "lx", "cont_dx");
    r.ny = whole(scene.ly, r.dx, "ly", "cont_dx");
    if (r.nx < 3 || r.ny < 3)
      throw core::Error(
          "options -lx/-ly with -cont_dx give fewer than 3 columns in a direction; use -cont_lateral "
          "uniform for a laterally uniform layer");
  }
  r.initial_mode = static_cast<int>(c.integer("cont_initial_mode"));
  if (r.initial_mode > 0 && (r.lateral == Lateral::uniform || 2 * r.initial_mode >= r.nx))
    throw core::Error("option -cont_initial_mode = " + c.text("cont_initial_mode") +
                      ": a lateral mode needs -cont_lateral resolved and 2 m below the " + std::to_string(r.nx) +
                      " columns along x");
  if (c.real("cont_nu_max") >= c.real("cont_nu_c"))
    throw core::Error("option -cont_nu_max = " + c.text("cont_nu_max") +
                      " must be below -cont_nu_c = " + c.text("cont_nu_c"));
  if (c.real("cont_nu_f") >= c.real("cont_nu_c")) throw core::Error("option -cont_nu_f must be below -cont_nu_c");
  const long long stages = c.integer("cont_stages");
  const std::string& scheme = c.text("cont_scheme");
  if (stages != 0) {
    const long long root = std::llround(std::sqrt(double(stages)));
    if (scheme == "euler")
      throw core::Error("option -cont_stages = " + c.text("cont_stages") + ": forward Euler has one stage (use 0)");
    if (scheme == "ssp2" && stages < 2)
      throw core::Error("option -cont_stages = " + c.text("cont_stages") + ": ssp2 needs at least 2 stages");
    if (scheme == "ssp3" && (stages < 4 || root * root != stages))
      throw core::Error("option -cont_stages = " + c.text("cont_stages") +
                        ": ssp3 needs a square number of stages, 4, 9, 16, ...");
  }
  if (c.boolean("cont_hydrostatic_reconstruction") && c.text("cont_flux") != "muscl" &&
      c.text("cont_flux") != "muscl_z")
    throw core::Error("option -cont_hydrostatic_reconstruction needs -cont_flux muscl_z or muscl (got " +
                      c.text("cont_flux") + ")");
  const double slab = scene.areal_density * (core::pi / 6.0) / scene.pour_fraction;
  if (slab >= 0.5 * r.height)
    throw core::Error("option -cont_height = " + c.text("cont_height") + " leaves no room above the layer (depth " +
                      std::to_string(slab) + ")");

  SolverSettings& s = r.solver;
  s.cells = {r.nx, r.ny, r.nz};
  ModelParams& m = s.model;
  m.closures.restitution = scene.restitution;
  m.closures.law =
      c.text("cont_restitution_law") == "bizon_thermal" ? RestitutionLaw::bizon_thermal : RestitutionLaw::constant;
  if (m.closures.law != RestitutionLaw::constant && c.boolean("cont_hydrostatic_reconstruction"))
    throw core::Error(
        "option -cont_restitution_law = bizon_thermal: not with -cont_hydrostatic_reconstruction (its face "
        "densities assume the constant law)");
  m.closures.nu_c = c.real("cont_nu_c");
  m.closures.nu_f = c.real("cont_nu_f");
  m.closures.nu_max = c.real("cont_nu_max");
  m.closures.nu_transport = c.real("cont_nu_transport");
  m.closures.transport_scale = c.real("cont_transport_scale");
  m.closures.contact_pressure = c.real("cont_contact_pressure");
  m.closures.contact_nu = c.real("cont_contact_nu");
  m.closures.contact_upwind = c.boolean("cont_contact_upwind");
  if (m.closures.contact_pressure > 0 && m.closures.contact_nu >= m.closures.nu_max)
    throw core::Error("option -cont_contact_nu = " + c.text("cont_contact_nu") +
                      " must be below -cont_nu_max = " + c.text("cont_nu_max"));
  if (m.closures.contact_upwind && !(m.closures.contact_pressure > 0))
    throw core::Error("option -cont_contact_upwind needs -cont_contact_pressure > 0");
  if (m.closures.contact_pressure > 0 && c.boolean("cont_hydrostatic_reconstruction"))
    throw core::Error(
        "option -cont_contact_pressure: not with -cont_hydrostatic_reconstruction (its face pressures leave the "
        "contact pressure out)");
  m.spacing = {r.dx, r.dx, dz};
  m.walls = true;
  const auto tang = c.text("cont_bc_tangential") == "no_slip" ? TangentialBC::no_slip : TangentialBC::free_slip;
  m.bottom.tangential = m.top.tangential = tang;
  m.bottom.thermal = thermal(c.text("cont_bc_plate"));
  m.top.thermal = thermal(c.text("cont_bc_ceiling"));
  m.bottom.restitution = m.top.restitution = c.real("cont_wall_restitution");
  m.bottom.temperature = m.top.temperature = c.real("cont_wall_temperature");
  m.density_floor = c.real("cont_density_floor");
  const double active = c.real("cont_active_threshold");
  if (active > 0 && !(active > 1))
    throw core::Error("option -cont_active_threshold = " + c.text("cont_active_threshold") +
                      ": the lid's density must exceed the density floor (> 1), or 0 computes every plane");
  s.active_density = active * m.density_floor;
  s.active_margin = int(std::ceil(c.real("cont_active_margin") / dz - 1e-9));
  m.temperature_floor = c.real("cont_temperature_floor");
  m.temperature_max = c.real("cont_temperature_max");
  m.speed_max = c.real("cont_speed_max");
  m.lateral_dissipation = c.real("cont_lateral_dissipation");
  m.lateral_shock = c.real("cont_lateral_shock");
  m.diffusivity_max = c.real("cont_diffusivity_max");
  const auto& f = c.text("cont_flux");
  m.flux = f == "rusanov"   ? FluxScheme::rusanov
           : f == "muscl"   ? FluxScheme::muscl
           : f == "muscl_z" ? FluxScheme::muscl_z
                            : FluxScheme::central;
  const auto& l = c.text("cont_limiter");
  m.limiter = l == "minmod"     ? Limiter::minmod
              : l == "van_leer" ? Limiter::van_leer
              : l == "none"     ? Limiter::none
                                : Limiter::mc;
  m.cooling = true;
  m.gravity_work =
      c.text("cont_gravity_work") == "face" ? ModelParams::GravityWork::face : ModelParams::GravityWork::cell;
  m.hydrostatic_reconstruction = c.boolean("cont_hydrostatic_reconstruction");
  const auto& sc = c.text("cont_scheme");
  s.scheme = sc == "euler" ? Scheme::euler : (sc == "ssp3" ? Scheme::ssp3 : Scheme::ssp2);
  s.gravity = core::gravity;
  s.drive_gamma = scene.gamma;
  s.drive_omega = scene.omega;
  s.stages = stages_of(s.scheme, static_cast<int>(c.integer("cont_stages")));
  s.cfl = c.real("cont_cfl");
  if (s.cfl == 0) s.cfl = 0.8 * ssp_coefficient(s.scheme, s.stages);
  s.cooling_fraction = c.real("cont_cooling_fraction");
  s.dt_max = c.real("cont_dt_max");
  s.dt_floor = c.real("cont_dt_floor");
  s.step_retries = static_cast<int>(c.integer("cont_step_retries"));

  r.initial_temperature = c.real("cont_initial_temperature");
  r.initial_noise = c.real("cont_initial_noise");
  r.initial_state = c.text("cont_initial_state");
  r.initial_md = c.text("cont_initial_md");
  if (!r.initial_md.empty() && !r.initial_state.empty())
    throw core::Error("options -cont_initial_md and -cont_initial_state both give the initial state: give one");
  r.initial_md_smoothing = c.real("cont_initial_md_smoothing");
  r.initial_md_min_density = c.real("cont_initial_md_min_density");
  r.initial_state_noise = c.real("cont_initial_state_noise");
  if (r.initial_state_noise > 0 && r.initial_state.empty() && r.initial_md.empty())
    throw core::Error("option -cont_initial_state_noise = " + c.text("cont_initial_state_noise") +
                      " perturbs a loaded state: it needs -cont_initial_state or -cont_initial_md");
  r.profiles = c.boolean("cont_profiles");
  r.floor_conserve = c.boolean("cont_floor_conserve");
  r.profile_phases = static_cast<int>(c.integer("cont_profile_phases"));
  r.profile_dz = c.real("cont_profile_dz");
  r.profile_height = c.real("cont_profile_height");
  r.zcm_every = c.integer("cont_zcm_every");
  r.fields_every = c.integer("cont_fields_every");
  r.checkpoint_every = c.integer("cont_checkpoint_every");
  return r;
}

}  // namespace continuum
