#include "continuum/solver.hpp"

#include <petsc/private/petscimpl.h>  // PetscObjectStateGet (a developer-level call in PETSc 3.18)

#include <algorithm>
#include <cmath>
#include <string>

#include "continuum/boundary.hpp"
#include "core/error.hpp"
#include "core/exact_reduce.hpp"

namespace continuum {

int stages_of(Scheme s, int requested) {
  switch (s) {
    case Scheme::euler:
      return 1;
    case Scheme::ssp2:
      return requested ? requested : 2;
    case Scheme::ssp3:
      return requested ? requested : 9;
  }
  return 1;
}

double ssp_coefficient(Scheme s, int stages) {
  const int st = stages_of(s, stages);
  switch (s) {
    case Scheme::euler:
      return 1;
    case Scheme::ssp2:
      return st - 1;
    case Scheme::ssp3:
      return st - std::sqrt(double(st));
  }
  return 1;
}

const char* scheme_name(Scheme s) {
  switch (s) {
    case Scheme::euler:
      return "euler";
    case Scheme::ssp2:
      return "ssp2";
    case Scheme::ssp3:
      return "ssp3";
  }
  return "?";
}

double SolverSettings::cell_volume() const {
  double v = 1.0;
  for (int d = 0; d < 3; ++d)
    if (cells[d] > 1) v *= model.spacing[d];
  return v;
}

bool Solver::s_force_scatter = false;

Solver::Solver(MPI_Comm comm, const SolverSettings& s)
    : m_comm(comm), m_settings(s), m_kernel(s.model), m_policy(s.cfl, s.cooling_fraction, s.dt_max, s.dt_floor) {
  core::check_petsc(setup(), "continuum solver set-up");
}

Solver::~Solver() {
  for (Partial& p : m_partials) {
    TSDestroy(&p.ts);
    VecDestroy(&p.solution);
    VecDestroy(&p.global);
    VecDestroy(&p.local);
    DMDestroy(&p.dm);
  }
  VecDestroy(&m_local);
  VecDestroy(&m_u);
  TSDestroy(&m_ts);
  DMDestroy(&m_dm);
}

PetscErrorCode Solver::setup() {
  PetscFunctionBeginUser;
  const auto& s = m_settings;
  const int sw = RhsKernel::stencil_width(s.model.flux);
  const DMBoundaryType bz = s.model.walls ? DM_BOUNDARY_GHOSTED : DM_BOUNDARY_PERIODIC;
  if (s.column()) {
    PetscCall(DMDACreate1d(m_comm, bz, s.cells[2], ndof, sw, nullptr, &m_dm));
  } else {
    // Whole columns on each rank (processors in z = 1): the column sums behind z_cm(x, y) are then
    // local and exact, and the horizontal decomposition is the one the patterns need.
    PetscCall(DMDACreate3d(m_comm, DM_BOUNDARY_PERIODIC, DM_BOUNDARY_PERIODIC, bz, DMDA_STENCIL_BOX, s.cells[0],
                           s.cells[1], s.cells[2], PETSC_DECIDE, PETSC_DECIDE, 1, ndof, sw, nullptr, nullptr, nullptr,
                           &m_dm));
  }
  PetscCall(DMSetFromOptions(m_dm));
  PetscCall(DMSetUp(m_dm));
  const char* names[ndof] = {"n", "nux", "nuy", "nuz", "E"};
  for (int c = 0; c < ndof; ++c) PetscCall(DMDASetFieldName(m_dm, c, names[c]));
  PetscCall(DMCreateGlobalVector(m_dm, &m_u));
  PetscCall(PetscObjectSetName((PetscObject)m_u, "state"));
  PetscCall(DMCreateLocalVector(m_dm, &m_local));
  int nranks = 1;
  MPI_Comm_size(m_comm, &nranks);
  m_serial = nranks == 1 && !s_force_scatter;
  m_partial_ok = m_serial || !s.column();

  PetscInt xs, ys, zs, xm, ym, zm, gxs, gys, gzs, gxm, gym, gzm;
  PetscCall(DMDAGetCorners(m_dm, &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAGetGhostCorners(m_dm, &gxs, &gys, &gzs, &gxm, &gym, &gzm));
  if (s.column()) {  // the DMDA's x is our z
    m_box.global = {1, 1, s.cells[2]};
    m_box.start = {0, 0, int(xs)};
    m_box.size = {1, 1, int(xm)};
    m_box.ghost_start = {0, 0, int(gxs)};
    m_box.ghost_size = {1, 1, int(gxm)};
  } else {
    m_box.global = s.cells;
    m_box.start = {int(xs), int(ys), int(zs)};
    m_box.size = {int(xm), int(ym), int(zm)};
    m_box.ghost_start = {int(gxs), int(gys), int(gzs)};
    m_box.ghost_size = {int(gxm), int(gym), int(gzm)};
  }
  PetscCheck(!s.model.walls || m_box.size[2] >= sw, m_comm, PETSC_ERR_ARG_OUTOFRANGE,
             "each rank needs at least %d cells in z", sw);
  m_lid = m_box.global[2];

  PetscCall(create_ts(m_dm, m_u, &m_ts));
  PetscFunctionReturn(0);
}

PetscErrorCode Solver::create_ts(DM dm, Vec solution, TS* out) {
  PetscFunctionBeginUser;
  const auto& s = m_settings;
  TS ts;
  PetscCall(TSCreate(m_comm, &ts));
  if (dm) PetscCall(TSSetDM(ts, dm));
  PetscCall(TSSetProblemType(ts, TS_NONLINEAR));
  PetscCall(TSSetRHSFunction(ts, nullptr, &Solver::rhs_callback, this));
  switch (s.scheme) {
    case Scheme::euler:
      PetscCall(TSSetType(ts, TSEULER));
      break;
    case Scheme::ssp2:
      PetscCall(TSSetType(ts, TSSSP));
      PetscCall(TSSSPSetType(ts, TSSSPRKS2));
      break;
    case Scheme::ssp3:
      PetscCall(TSSetType(ts, TSSSP));
      PetscCall(TSSSPSetType(ts, TSSSPRKS3));
      break;
  }
  PetscCall(TSSetSolution(ts, solution));
  PetscCall(TSSetTime(ts, 0.0));
  PetscCall(TSSetTimeStep(ts, 1e-3));
  PetscCall(TSSetMaxTime(ts, 1e300));  // the driver ends the run; TSStep only wants a finite bound
  PetscCall(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_STEPOVER));
  TSAdapt adapt;
  PetscCall(TSGetAdapt(ts, &adapt));
  PetscCall(TSAdaptSetType(adapt, TSADAPTNONE));  // the step is ours (TimeStepPolicy)
  PetscCall(TSSetFromOptions(ts));
  // The stages after TSSetFromOptions: -cont_stages (recorded with the configuration) decides, not
  // PETSc's own -ts_ssp_nstages. ssp2 with s stages is Ketcheson's SSP(s,2) (coefficient s - 1; s = 2 is
  // Heun), ssp3 with n^2 stages SSP(n^2,3) (coefficient n^2 - n).
  if (s.scheme != Scheme::euler) PetscCall(TSSSPSetNumStages(ts, stages_of(s.scheme, s.stages)));
  PetscCall(TSSetUp(ts));
  *out = ts;
  PetscFunctionReturn(0);
}

// The TS of the planes below the lid: the same scheme on a vector holding the first `planes` planes of
// the state in place (its owned layout is a prefix of the state's: whole columns per rank, or one rank),
// so that the scheme's vector operations move those planes only. One per height, made when first needed.
Solver::Partial& Solver::partial() {
  const int planes = partial_planes();
  auto it = std::find_if(m_partials.begin(), m_partials.end(), [&](const Partial& p) { return p.planes == planes; });
  if (it != m_partials.end()) return *it;
  m_partials.push_back(Partial{});
  m_partials.back().planes = planes;
  return m_partials.back();
}

TS Solver::ts_for_step() {
  const int planes = partial_planes();
  if (planes >= m_box.global[2] || !m_partial_ok) return m_ts;
  Partial& p = partial();
  if (!p.ts) {
    double* u = nullptr;
    core::check_petsc(VecGetArray(m_u, &u), "VecGetArray");
    const PetscInt n = PetscInt(std::size_t(m_box.size[0]) * std::size_t(m_box.size[1]) *
                                std::size_t(std::clamp(planes - m_box.start[2], 0, m_box.size[2])) * ndof);
    core::check_petsc(VecCreateMPIWithArray(m_comm, ndof, n, PETSC_DECIDE, u, &p.solution), "VecCreateMPIWithArray");
    core::check_petsc(VecRestoreArray(m_u, &u), "VecRestoreArray");
    core::check_petsc(create_ts(nullptr, p.solution, &p.ts), "TS of the planes below the lid");
  }
  return p.ts;
}

double Solver::time() const {
  return m_time;
}

void Solver::set_time(double t) {
  m_time = t;
  core::check_petsc(TSSetTime(m_ts, t), "TSSetTime");
}

double Solver::g_eff(double t) const {
  return m_settings.gravity * (1.0 - m_settings.drive_gamma * std::sin(m_settings.drive_omega * t));
}

void Solver::set_state(const std::function<void(int, int, int, double*)>& f) {
  m_outside_write = true;
  double* u = nullptr;
  core::check_petsc(VecGetArray(m_u, &u), "VecGetArray");
  const Box& b = m_box;
  std::size_t c = 0;
  for (int k = 0; k < b.size[2]; ++k)
    for (int j = 0; j < b.size[1]; ++j)
      for (int i = 0; i < b.size[0]; ++i, ++c) f(b.start[0] + i, b.start[1] + j, b.start[2] + k, u + ndof * c);
  core::check_petsc(VecRestoreArray(m_u, &u), "VecRestoreArray");
}

void Solver::with_owned(const std::function<void(const double*)>& f) const {
  const double* u = nullptr;
  core::check_petsc(VecGetArrayRead(m_u, &u), "VecGetArrayRead");
  f(u);
  core::check_petsc(VecRestoreArrayRead(m_u, &u), "VecRestoreArrayRead");
}

PetscErrorCode Solver::rhs_callback(TS, PetscReal t, Vec U, Vec F, void* ctx) {
  PetscFunctionBeginUser;
  PetscCall(static_cast<Solver*>(ctx)->rhs_impl(t, U, F));
  PetscFunctionReturn(0);
}

Box Solver::active_box() const {
  if (m_lid >= m_box.global[2]) return m_box;
  const int sw = RhsKernel::stencil_width(m_settings.model.flux);
  Box e = m_box;
  e.global[2] = m_lid;
  e.size[2] = std::clamp(m_lid - m_box.start[2], 0, m_box.size[2]);
  const int gend = std::min(m_box.ghost_start[2] + m_box.ghost_size[2], m_lid + sw);
  e.ghost_size[2] = std::max(0, gend - m_box.ghost_start[2]);
  return e;
}

int Solver::update_lid() {
  const int nz = m_box.global[2];
  const auto& s = m_settings;
  if (!(s.active_density > 0) || !s.model.walls) return m_lid = nz;
  // The highest owned plane holding a cell denser than active_density (scanned from the top down).
  int high = -1;
  const std::size_t per_plane = std::size_t(m_box.size[0]) * std::size_t(m_box.size[1]);
  with_owned([&](const double* u) {
    // The planes from the lid up kept their state since the lid was set above every dense plane, so
    // unless the state was set from outside since then, the scan starts below the lid.
    const int top = m_outside_write ? m_box.size[2] : std::clamp(m_lid - m_box.start[2], 0, m_box.size[2]);
    for (int k = top - 1; k >= 0 && high < 0; --k)
      for (std::size_t c = 0; c < per_plane; ++c)
        if (u[ndof * (std::size_t(k) * per_plane + c)] > s.active_density) {
          high = m_box.start[2] + k;
          break;
        }
  });
  int global_high = -1;
  MPI_Allreduce(&high, &global_high, 1, MPI_INT, MPI_MAX, m_comm);
  // At least 2 stencils of planes, so that every kernel has an interior.
  const int least = 2 * RhsKernel::stencil_width(s.model.flux);
  m_lid = std::clamp(global_high + 1 + s.active_margin, std::min(least, nz), nz);
  return m_lid;
}

PetscErrorCode Solver::partial_exchange(Vec U, double* ul) {
  PetscFunctionBeginUser;
  Partial& p = partial();
  if (!p.dm) {
    PetscInt M, N, P, m, n, pz, dof, sw;
    DMBoundaryType bx, by, bz;
    DMDAStencilType stype;
    PetscCall(DMDAGetInfo(m_dm, nullptr, &M, &N, &P, &m, &n, &pz, &dof, &sw, &bx, &by, &bz, &stype));
    const PetscInt *lx, *ly, *lz;
    PetscCall(DMDAGetOwnershipRanges(m_dm, &lx, &ly, &lz));
    PetscCheck(pz == 1, m_comm, PETSC_ERR_PLIB, "partial exchange needs whole columns on each rank");
    PetscCall(DMDACreate3d(m_comm, bx, by, bz, stype, M, N, p.planes, m, n, 1, dof, sw, lx, ly, nullptr, &p.dm));
    PetscCall(DMSetUp(p.dm));
    PetscInt xm, ym, zm, gxm, gym, gzm;
    PetscCall(DMDAGetCorners(p.dm, nullptr, nullptr, nullptr, &xm, &ym, &zm));
    PetscCall(DMDAGetGhostCorners(p.dm, nullptr, nullptr, nullptr, &gxm, &gym, &gzm));
    // The prefix property: the same x-y blocks as the main grid's.
    PetscCheck(int(xm) == m_box.size[0] && int(ym) == m_box.size[1] && int(gxm) == m_box.ghost_size[0] &&
                   int(gym) == m_box.ghost_size[1],
               m_comm, PETSC_ERR_PLIB, "partial exchange: lateral blocks differ from the main grid's");
    PetscCall(VecCreateMPIWithArray(m_comm, dof, xm * ym * zm * dof, PETSC_DECIDE, nullptr, &p.global));
    PetscCall(VecCreateSeqWithArray(PETSC_COMM_SELF, dof, gxm * gym * gzm * dof, nullptr, &p.local));
  }
  const double* ug = nullptr;
  PetscCall(VecGetArrayRead(U, &ug));
  PetscCall(VecPlaceArray(p.global, const_cast<double*>(ug)));  // only read by the scatter
  PetscCall(VecPlaceArray(p.local, ul));
  PetscCall(DMGlobalToLocalBegin(p.dm, p.global, INSERT_VALUES, p.local));
  PetscCall(DMGlobalToLocalEnd(p.dm, p.global, INSERT_VALUES, p.local));
  PetscCall(VecResetArray(p.local));
  PetscCall(VecResetArray(p.global));
  PetscCall(VecRestoreArrayRead(U, &ug));
  PetscFunctionReturn(0);
}

PetscErrorCode Solver::rhs_impl(PetscReal t, Vec U, Vec F) {
  PetscFunctionBeginUser;
  double* ul = nullptr;
  double* f = nullptr;
  // Below the lid only (the whole grid when there is none): the planes above keep their state.
  const bool lid = m_lid < m_box.global[2];
  const Box b = active_box();
  if (m_serial) {  // one rank: the periodic ghost copy directly (PETSc's general scatter costs ~10 %)
    const double* ug = nullptr;
    PetscCall(VecGetArrayRead(U, &ug));
    PetscCall(VecGetArray(m_local, &ul));
    serial_ghost_exchange(b, m_settings.model, ug, ul);
    PetscCall(VecRestoreArrayRead(U, &ug));
  } else if (lid && m_partial_ok && partial_planes() < m_box.global[2]) {  // only the planes below the lid
    PetscCall(VecGetArray(m_local, &ul));
    PetscCall(partial_exchange(U, ul));
  } else {
    PetscCall(DMGlobalToLocalBegin(m_dm, U, INSERT_VALUES, m_local));
    PetscCall(DMGlobalToLocalEnd(m_dm, U, INSERT_VALUES, m_local));
    PetscCall(VecGetArray(m_local, &ul));
  }
  PetscCall(VecGetArray(F, &f));
  if (b.size[2] > 0) {
    fill_wall_ghosts(b, m_settings.model, ul, lid);
    m_kernel.evaluate(b, ul, g_eff(t), f, lid);
  }
  // The planes above the lid get a zero RHS. A vector this function wrote last (its PETSc state unchanged
  // since) is zero from the lid of that call up already: only the planes between the two lids are cleared.
  const std::size_t per_plane = std::size_t(m_box.size[0]) * std::size_t(m_box.size[1]);
  PetscInt f_size = 0;  // the whole state's, or the planes of the lid's TS (ts_for_step)
  PetscCall(VecGetLocalSize(F, &f_size));
  const std::size_t f_cells = std::size_t(f_size) / ndof;
  std::size_t clear_to = f_cells;
  PetscObjectState state_before;
  PetscObjectId id;
  PetscCall(PetscObjectStateGet((PetscObject)F, &state_before));
  PetscCall(PetscObjectGetId((PetscObject)F, &id));  // unique per object (an address may be reused)
  auto known = std::find_if(m_zeroed.begin(), m_zeroed.end(), [&](const Zeroed& z) { return z.id == id; });
  if (known != m_zeroed.end() && known->state == state_before)
    clear_to = std::min(
        f_cells,
        std::max(b.owned_cells(), per_plane * std::size_t(std::clamp(known->lid - m_box.start[2], 0, m_box.size[2]))));
  std::fill(f + ndof * b.owned_cells(), f + ndof * clear_to, 0.0);
  PetscCall(VecRestoreArray(F, &f));
  PetscObjectState state_after;
  PetscCall(PetscObjectStateGet((PetscObject)F, &state_after));
  if (known == m_zeroed.end()) {
    if (m_zeroed.size() >= 8) m_zeroed.erase(m_zeroed.begin());
    m_zeroed.push_back({id, 0, 0});
    known = m_zeroed.end() - 1;
  }
  known->state = state_after;
  known->lid = m_lid;
  PetscCall(VecRestoreArray(m_local, &ul));
  PetscCall(PetscLogFlops(600.0 * double(b.owned_cells())));
  PetscFunctionReturn(0);
}

void Solver::rhs(double t, Vec U, Vec F) {
  core::check_petsc(rhs_impl(t, U, F), "continuum RHS");
}

Rates Solver::rates() const {
  Rates r;
  const Box b = active_box();  // the planes below the lid: those the step changes
  with_owned([&](const double* u) { r = local_rates(b, u, m_settings.model, m_kernel.closures()); });
  Rates g;
  MPI_Allreduce(r.data(), g.data(), Rates::size, MPI_DOUBLE, MPI_MAX, m_comm);
  return g;
}

StepChoice Solver::step(double t_event, Limit event) {
  const double t = time();
  update_lid();
  m_lid_plane_steps += m_lid;
  m_lid_max = std::max(m_lid_max, m_lid);
  const Rates r = rates();
  m_last_rates = r;
  StepChoice c = m_policy.choose(r, t, t_event, event);
  TS ts = ts_for_step();  // the whole grid's, or that of the planes below the lid
  // The planes above the lid that the TS's vector holds see a zero RHS, but the scheme's combinations of
  // stages (a u + b u with a + b = 1) need not give u back to the bit: they are kept aside and put back,
  // so that the planes above the lid keep their state exactly whichever TS steps (the same bits on any
  // rank count and with either ghost exchange). With retries the planes below are kept too: a rejected
  // step starts again from them.
  Vec sol = nullptr;
  core::check_petsc(TSGetSolution(ts, &sol), "TSGetSolution");
  PetscInt held = 0;
  core::check_petsc(VecGetLocalSize(sol, &held), "VecGetLocalSize");
  const std::size_t active_cells = active_box().owned_cells();
  const std::size_t frozen0 = ndof * active_cells, frozen1 = std::size_t(held);
  const int retries = m_settings.step_retries;
  const std::size_t kept0 = retries > 0 ? 0 : frozen0;  // m_kept holds [kept0, frozen1) of the TS's vector
  double* uf = nullptr;
  if (frozen1 > kept0) {
    core::check_petsc(VecGetArray(m_u, &uf), "VecGetArray");
    m_kept.assign(uf + kept0, uf + frozen1);
    core::check_petsc(VecRestoreArray(m_u, &uf), "VecRestoreArray");
  }
  for (int attempt = 0;; ++attempt) {
    core::check_petsc(TSSetTime(ts, t), "TSSetTime");
    core::check_petsc(TSSetTimeStep(ts, c.dt), "TSSetTimeStep");
    core::check_petsc(TSStep(ts), "TSStep");
    long long bad = 0;
    if (frozen1 > kept0) {  // always with retries (kept0 = 0)
      core::check_petsc(VecGetArray(m_u, &uf), "VecGetArray");
      std::copy(m_kept.begin() + std::ptrdiff_t(frozen0 - kept0), m_kept.end(), uf + frozen0);
      if (retries > 0) bad = static_cast<long long>(inadmissible_cells(active_cells, uf));
      core::check_petsc(VecRestoreArray(m_u, &uf), "VecRestoreArray");
    }
    if (retries == 0) break;
    long long bad_all = 0;
    MPI_Allreduce(&bad, &bad_all, 1, MPI_LONG_LONG, MPI_SUM, m_comm);
    if (bad_all == 0) break;
    if (attempt == retries || !(0.5 * c.dt >= m_settings.dt_floor)) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "step rejected %d times at t = %.9g: a step of %.3g still leaves %lld cell(s) with a non-finite "
                    "value or a solid fraction above 1 (-cont_step_retries = %d, -cont_dt_floor = %.3g)",
                    attempt + 1, t, c.dt, bad_all, retries, m_settings.dt_floor);
      std::string what = buf;
      // The commonest cause where the layer rests on the plate (Gamma < 1, or a long contact phase): the
      // closures as specified let a cold layer compact without bound (docs/continuum.md "Contact pressure").
      if (m_settings.model.closures.contact_pressure == 0)
        what +=
            "; if nu_max in the progress lines rose towards 1, the cold layer compacted past close packing, "
            "which the closures as specified allow: -cont_contact_pressure stops it (docs/continuum.md "
            "\"Contact pressure\")";
      throw core::Error(what);
    }
    ++m_rejected;
    core::check_petsc(VecGetArray(m_u, &uf), "VecGetArray");
    std::copy(m_kept.begin(), m_kept.begin() + std::ptrdiff_t(frozen0), uf);
    core::check_petsc(VecRestoreArray(m_u, &uf), "VecRestoreArray");
    if (c.limit != Limit::retry) m_policy.recount(c.limit, Limit::retry);
    c.limit = Limit::retry;
    c.dt *= 0.5;
  }
  PetscReal t_after = 0;
  core::check_petsc(TSGetTime(ts, &t_after), "TSGetTime");
  m_time = t_after;
  // Land exactly on the event instant (t + (t_event - t) need not round to t_event).
  if (c.dt == t_event - t) set_time(t_event);
  double* u = nullptr;
  core::check_petsc(VecGetArray(m_u, &u), "VecGetArray");
  // The planes above the lid kept their state through the step, so the floors, which held there after
  // the step that left them, are a no-op there: only the planes below are visited -- after a state set
  // from outside (set_state, from_natural, restore_mass), all of them once.
  const FloorReport fr = enforce_floors(m_outside_write ? m_box : active_box(), m_settings.model, u);
  m_outside_write = false;
  core::check_petsc(VecRestoreArray(m_u, &u), "VecRestoreArray");
  add_floor_report(fr);
  ++m_steps;
  return c;
}

void Solver::add_floor_report(const FloorReport& fr) {
  m_floors.mass_added += fr.mass_added;
  m_floors.energy_added += fr.energy_added;
  m_floors.density_cells += fr.density_cells;
  m_floors.temperature_cells += fr.temperature_cells;
  m_floors.negative_cells += fr.negative_cells;
  m_floors.vacuum_negative_cells += fr.vacuum_negative_cells;
  m_floors.speed_cells += fr.speed_cells;
  m_floors.speed_seen = std::max(m_floors.speed_seen, fr.speed_seen);
  m_floors.runaway_terms += fr.runaway_terms;
}

std::array<core::ExactSum, 2> Solver::floor_sums_total() const {
  const core::ExactSum sums[2] = {m_floors.mass_added, m_floors.energy_added};
  const std::vector<core::ExactSum> g = core::exact_allreduce_sums(m_comm, sums);
  return {g[0], g[1]};
}

FloorTotals Solver::floors_total() const {
  const auto sums = floor_sums_total();
  long long c[6] = {m_floors.density_cells,         m_floors.temperature_cells, m_floors.negative_cells,
                    m_floors.vacuum_negative_cells, m_floors.speed_cells,       m_floors.runaway_terms},
            gc[6];
  MPI_Allreduce(c, gc, 6, MPI_LONG_LONG, MPI_SUM, m_comm);
  const double v = m_settings.cell_volume();
  FloorTotals r;
  r.mass_added = sums[0].value() * v;
  r.energy_added = sums[1].value() * v;
  r.density_cells = gc[0];
  r.temperature_cells = gc[1];
  r.negative_cells = gc[2];
  r.vacuum_negative_cells = gc[3];
  r.speed_cells = gc[4];
  r.runaway_terms = gc[5];
  MPI_Allreduce(&m_floors.speed_seen, &r.speed_seen, 1, MPI_DOUBLE, MPI_MAX, m_comm);
  return r;
}

Totals Solver::totals() const {
  // Exact fixed-point sums: the totals (and the series' mass_drift) are the same bits on any rank count.
  std::array<core::ExactSum, ndof> loc;
  with_owned([&](const double* u) {
    for (std::size_t c = 0; c < m_box.owned_cells(); ++c)
      for (int d = 0; d < ndof; ++d) loc[d].add(u[ndof * c + d]);
  });
  const std::vector<double> glob = core::exact_allreduce(m_comm, loc);
  const double v = m_settings.cell_volume();
  Totals t;
  t.mass = glob[0] * v;
  for (int d = 0; d < 3; ++d) t.momentum[d] = glob[1 + d] * v;
  t.energy = glob[4] * v;
  return t;
}

namespace {
// [1/sigma^3]: the unit of MassCount, per cell. int64 holds sums of n over cells up to 2^27 = 1.3e8,
// guarded at 2^26 (the paper's 126^2 layer on its default grid: ~1e5); one cell's rounding is at most
// 7e-12, which leaves the 1 x 1 x 320 column's mass ~1e-10 relative off its target.
constexpr double mass_quantum = 0x1p-36;
constexpr double mass_count_max = 0x1p26;
}  // namespace

Solver::MassCount Solver::mass_count() const {
  const double dense_n = vacuum_density(m_settings.model);
  long long loc[2] = {0, 0};
  double approx = 0;
  with_owned([&](const double* u) {
    for (std::size_t c = 0; c < m_box.owned_cells(); ++c) {
      const double n = u[ndof * c];
      approx += std::abs(n);
      const long long q = std::llround(n / mass_quantum);
      loc[0] += q;
      if (n >= dense_n) loc[1] += q;
    }
  });
  double approx_all = 0;
  MPI_Allreduce(&approx, &approx_all, 1, MPI_DOUBLE, MPI_SUM, m_comm);
  if (!(approx_all < mass_count_max))
    throw core::Error("continuum: the layer's sum of n over cells (" + std::to_string(approx_all) +
                      ") is too large for the exact mass count; run with -cont_floor_conserve false");
  long long glob[2];
  MPI_Allreduce(loc, glob, 2, MPI_LONG_LONG, MPI_SUM, m_comm);
  return MassCount{glob[0], glob[1]};
}

double Solver::restore_mass(long long target) {
  const MassCount m = mass_count();
  if (m.dense <= 0 || m.all == target) return 0.0;
  const double excess = double(m.all - target), f = 1.0 - excess / double(m.dense);
  const double dense_n = vacuum_density(m_settings.model);
  double* u = nullptr;
  m_outside_write = true;  // it may scale cells above the lid
  core::check_petsc(VecGetArray(m_u, &u), "VecGetArray");
  for (std::size_t c = 0; c < m_box.owned_cells(); ++c) {
    double* U = u + ndof * c;
    if (U[0] >= dense_n)
      for (int d = 0; d < ndof; ++d) U[d] *= f;
  }
  core::check_petsc(VecRestoreArray(m_u, &u), "VecRestoreArray");
  return excess * mass_quantum * m_settings.cell_volume();
}

Vec Solver::create_natural() const {
  Vec n = nullptr;
  core::check_petsc(DMDACreateNaturalVector(m_dm, &n), "DMDACreateNaturalVector");
  return n;
}

void Solver::to_natural(Vec natural) const {
  core::check_petsc(DMDAGlobalToNaturalBegin(m_dm, m_u, INSERT_VALUES, natural), "DMDAGlobalToNatural");
  core::check_petsc(DMDAGlobalToNaturalEnd(m_dm, m_u, INSERT_VALUES, natural), "DMDAGlobalToNatural");
}

void Solver::from_natural(Vec natural) {
  m_outside_write = true;
  core::check_petsc(DMDANaturalToGlobalBegin(m_dm, natural, INSERT_VALUES, m_u), "DMDANaturalToGlobal");
  core::check_petsc(DMDANaturalToGlobalEnd(m_dm, natural, INSERT_VALUES, m_u), "DMDANaturalToGlobal");
}

}  // namespace continuum
