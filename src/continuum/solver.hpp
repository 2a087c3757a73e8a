#pragma once
// The PETSc side of the continuum model: a DMDA holding the conserved fields (5 dof per cell; 3-D,
// periodic in x and y, walls in z; or a 1-D DMDA in z for the laterally uniform column), a TS with an
// explicit scheme, and one step at a time whose size the TimeStepPolicy chooses (one MPI_Allreduce).
// Owns every PETSc object; the physics lives in the pure kernels (rhs.hpp, boundary.hpp, time_step.hpp,
// positivity.hpp).
//
// Frame: the plate's. The walls are fixed at z = 0 (plate) and z = L_z (ceiling), and the gas feels the
// effective gravity g_eff(t) = g [1 - Gamma sin(omega t)] along -z (plate motion z_p = A(1 + sin wt),
// so -z_p'' = A w^2 sin wt adds to -g). Lab-frame heights are z + z_p(t).
#include <petscdmda.h>
#include <petscts.h>

#include <algorithm>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "continuum/kernels/grid_box.hpp"
#include "continuum/kernels/model.hpp"
#include "continuum/positivity.hpp"
#include "continuum/rhs.hpp"
#include "continuum/time_step.hpp"

namespace continuum {

enum class Scheme { euler, ssp2, ssp3 };
const char* scheme_name(Scheme s);
// Runge-Kutta stages of a scheme: euler 1; ssp2 s >= 2 (SSP(s,2), coefficient s - 1; default 2 = Heun);
// ssp3 n^2 >= 4 (SSP(n^2,3), coefficient n^2 - n; default 9: docs/continuum.md "Many-stage SSP schemes").
// `requested` 0 selects the default.
int stages_of(Scheme s, int requested);
// SSP coefficient of the scheme with that many stages (a step of C times the forward-Euler limit is
// stable and positivity preserving up to C = this): euler 1, SSP(s,2) s - 1, SSP(n^2,3) n^2 - n.
double ssp_coefficient(Scheme s, int stages);

struct SolverSettings {
  ModelParams model;
  std::array<int, 3> cells{1, 1, 160};  // global cells; cells[0] = cells[1] = 1 selects the 1-D column
  double gravity = 1.0;                 // g (0 in verification tests)
  double drive_gamma = 0.0;             // Gamma
  double drive_omega = 0.0;             // omega
  Scheme scheme = Scheme::ssp2;
  int stages = 0;                  // SSP stages, 0: the scheme's own (ssp2 2, ssp3 9); see stages_of()
  double cfl = 0.4;                // C of the advective/viscous/conductive limits
  double cooling_fraction = 0.05;  // f_cool
  double dt_max = 1.0;             // absolute cap on the step
  double dt_floor = 1e-7;          // a physical step below this is a collapse (error)
  // The active height (docs/continuum.md "Active height"): > 0 puts a lid `active_margin` planes above
  // the highest plane holding a cell with n > active_density, recomputed at every step; the planes above
  // it keep their state through the step (no fluxes, no rates), and the lid is an adiabatic free-slip
  // wall. 0: every plane is computed up to the ceiling.
  double active_density = 0;
  int active_margin = 16;  // planes (-cont_active_margin 4 sigma at dz = 0.25)
  // A step that leaves a cell with a non-finite value or a solid fraction above 1 is redone at half the
  // step, up to this many times (then the run stops); 0: never (the floors and the next step's rates see
  // it). positivity.hpp inadmissible_cells().
  int step_retries = 8;
  bool column() const { return cells[0] == 1 && cells[1] == 1; }
  double cell_volume() const;  // of the active directions (the column: dz per unit area)
};

// Global sums (times the cell volume): mass, momentum, energy.
struct Totals {
  double mass = 0, momentum[3] = {0, 0, 0}, energy = 0;
};

class Solver {
 public:
  Solver(MPI_Comm comm, const SolverSettings& settings);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  MPI_Comm comm() const { return m_comm; }
  DM dm() const { return m_dm; }
  TS ts() const { return m_ts; }     // the whole grid's TS (the lid's own TS objects: ts_for_step)
  Vec state() const { return m_u; }  // the solution the TS advances (global ordering)
  const Box& box() const { return m_box; }
  const SolverSettings& settings() const { return m_settings; }
  RhsKernel& kernel() { return m_kernel; }
  TimeStepPolicy& policy() { return m_policy; }

  double time() const;
  void set_time(double t);
  long long steps() const { return m_steps; }
  // Steps rejected and redone smaller (each retry of a step counts once); restored from checkpoints.
  long long rejected_steps() const { return m_rejected; }
  void set_rejected_steps(long long r) { m_rejected = r; }
  void set_steps(long long s) { m_steps = s; }
  double g_eff(double t) const;

  // Sets the state cell by cell: f(i, j, k, U) with global indices, U the 5 conserved values.
  void set_state(const std::function<void(int, int, int, double*)>& f);
  // Reads the owned block (owned layout, ndof per cell) for diagnostics.
  void with_owned(const std::function<void(const double*)>& f) const;

  // One explicit step that lands on t_event if it is near (event = Limit::sample or cycle_end). Sets
  // the lid from the state first (update_lid). A step whose result is not admissible (positivity.hpp)
  // is redone from the same state at half the step, up to settings().step_retries times; the step
  // returned is the one taken (limit Limit::retry if it was redone).
  StepChoice step(double t_event, Limit event);
  // The active height: sets the lid plane from the current state (collective; the ceiling's plane
  // count when the lid is off) and returns it. rhs() and rates() compute the planes below it.
  int update_lid();
  int lid() const { return m_lid; }
  // Planes computed, summed over the steps taken (with lid_max, the largest lid): what the lid saved.
  long long lid_plane_steps() const { return m_lid_plane_steps; }
  int lid_max() const { return m_lid_max; }
  // F = dU/dt of state U at time t (the function the TS calls).
  void rhs(double t, Vec U, Vec F);

  Totals totals() const;  // collective
  // Mass in exact integer units: sum over cells of llround(n 2^36) (integers add exactly, so the global
  // sum has the same bits on any rank count), over all cells and over those with n >= vacuum_factor
  // n_floor. Collective.
  struct MassCount {
    long long all = 0, dense = 0;
  };
  MassCount mass_count() const;
  // Scales n, n u and E of the cells with n >= vacuum_factor n_floor by 1 - (all - target) / dense, so that
  // the mass returns to `target` (a mass_count().all) with u and T unchanged: the mass the density floor
  // added is taken back from the layer. Collective; returns the mass removed [m].
  double restore_mass(long long target);
  FloorTotals floors_total() const;  // everything the floors have added so far (collective)
  // The floors' running sums over all ranks, exact (for checkpoints; collective).
  std::array<core::ExactSum, 2> floor_sums_total() const;
  void set_floors_local(const FloorReport& r) { m_floors = r; }  // restores this rank's running totals
  const FloorReport& floors_local() const { return m_floors; }
  const Rates& last_rates() const { return m_last_rates; }  // global rates of the last step's start
  Rates rates() const;                                      // collective: global maxima of the current state's rates

  // Tests: solvers constructed while this is set use DMGlobalToLocal even on one rank.
  static bool s_force_scatter;

  // Natural-order copy of the state (rank-count independent layout), for output and checkpoints.
  Vec create_natural() const;
  void to_natural(Vec natural) const;
  void from_natural(Vec natural);

 private:
  static PetscErrorCode rhs_callback(TS ts, PetscReal t, Vec U, Vec F, void* ctx);
  PetscErrorCode create_ts(DM dm, Vec solution, TS* ts);  // the scheme of the settings on `solution`
  TS ts_for_step();
  double m_time = 0;
  PetscErrorCode setup();
  PetscErrorCode rhs_impl(PetscReal t, Vec U, Vec F);

  MPI_Comm m_comm;
  SolverSettings m_settings;
  RhsKernel m_kernel;
  TimeStepPolicy m_policy;
  DM m_dm = nullptr;
  TS m_ts = nullptr;
  Vec m_u = nullptr, m_local = nullptr;
  Box m_box;
  void add_floor_report(const FloorReport& r);
  Box active_box() const;  // m_box cut at the lid plane (global[2] = the lid)
  // What the planes below a lid need, per height (the lid rounded up to kPartialPlanes planes), made
  // when the lid first needs it: the step's TS on a vector that holds the state's first `planes` planes
  // in place (ts_for_step), and on several ranks (3-D grids) the ghost exchange of those planes: a DMDA
  // `planes` high with the main one's lateral decomposition, whose owned and ghosted arrays are prefixes
  // of the main ones (the same x-y blocks, planes from the plate up), so its scatter moves only those
  // planes and its vectors borrow the main arrays (VecPlaceArray; partial_exchange).
  struct Partial {
    int planes = 0;
    TS ts = nullptr;
    Vec solution = nullptr;
    DM dm = nullptr;
    Vec global = nullptr, local = nullptr;
  };
  static constexpr int kPartialPlanes = 32;
  PetscErrorCode partial_exchange(Vec U, double* local_array);  // fills local_array's planes below the lid
  int partial_planes() const {  // height of the Partial the lid needs (the grid's: none)
    return std::min(m_box.global[2], (m_lid + kPartialPlanes - 1) / kPartialPlanes * kPartialPlanes);
  }
  Partial& partial();  // the current height's (created empty)
  std::vector<Partial> m_partials;
  // The RHS vectors this solver wrote, with their PETSc state after the write and the lid they were
  // written under (planes from the lid up hold zeros while the state is unchanged).
  struct Zeroed {
    PetscObjectId id;
    PetscObjectState state;
    int lid;
  };
  std::vector<Zeroed> m_zeroed;
  // The stepping TS's vector kept through a step: the planes above the lid it holds (put back after the
  // step), and with retries also those below (a rejected step starts again from them).
  std::vector<double> m_kept;
  long long m_rejected = 0;
  // The state was changed outside step() (set_state, from_natural, restore_mass) since the last step:
  // the next lid scan and floors visit every plane, not only those below the lid.
  bool m_outside_write = true;
  bool m_serial = false;  // one rank: serial_ghost_exchange instead of DMGlobalToLocal
  // The planes below a lid can step and exchange on their own (Partial): one rank, or a 3-D grid (whole
  // columns per rank); not the 1-D column split in z over ranks.
  bool m_partial_ok = false;
  long long m_steps = 0;
  int m_lid = 0;  // planes [0, m_lid) are computed; m_box.global[2]: no lid (set in setup)
  long long m_lid_plane_steps = 0;
  int m_lid_max = 0;
  FloorReport m_floors;
  Rates m_last_rates;
};

}  // namespace continuum
