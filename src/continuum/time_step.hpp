#pragma once
// The explicit time step: the minimum of named limits, the winning one counted (physics.md §A.5,
// architecture rule 5). Per rank, local_rates() measures the fastest rates of the state (pure kernel);
// the solver reduces them (one MPI_Allreduce, MPI_MAX) and TimeStepPolicy::choose() turns them into
// the step:
//   advective   dt <= C / max sum_d (|u_d| + c) / dx_d             (c: adiabatic sound speed)
//   viscous     dt <= C / max 2 ((4/3) mu + lambda)/n sum_d dx_d^-2
//   conductive  dt <= C / max 2 kappa/((3/2) n) sum_d dx_d^-2
//   cooling     dt <= f_cool / max gamma/((3/2) n T)                (at most a fraction f_cool of T per step)
//   max_step    dt <= dt_max
//   event       the step lands exactly on the next sampling instant or the end of the cycle (a step
//               that would leave a sliver shorter than half a step is split into two equal ones)
//   retry       the step chosen so left an inadmissible state and was redone at half its size (or a
//               quarter, ...; Solver::step): counted instead of the limit that chose it
// A physical limit below dt_floor is a collapse of the step: choose() throws a collective core::Error.
#include <array>
#include <cstdint>
#include <string>

#include "continuum/kernels/closures.hpp"
#include "continuum/kernels/grid_box.hpp"
#include "continuum/kernels/model.hpp"

namespace continuum {

enum class Limit : int { advective = 0, viscous, conductive, cooling, max_step, sample, cycle_end, retry, count };
const char* limit_name(Limit l);

// Fastest rates of one block (1/time), and the largest solid fraction seen (a diagnostic of the
// dense-layer clipping at nu_max).
struct Rates {
  double advective = 0, viscous = 0, conductive = 0, cooling = 0, nu_max = 0;
  static constexpr int size = 5;
  double* data() { return &advective; }
};
static_assert(sizeof(Rates) == Rates::size * sizeof(double), "Rates is reduced as a plain array of doubles");

// u_owned: the owned block, ndof per cell.
Rates local_rates(const Box& box, const double* u_owned, const ModelParams& model, const Closures& cl);

struct StepChoice {
  double dt = 0;
  Limit limit = Limit::advective;
};

class TimeStepPolicy {
 public:
  TimeStepPolicy(double cfl, double cooling_fraction, double dt_max, double dt_floor)
      : m_cfl(cfl), m_fcool(cooling_fraction), m_dt_max(dt_max), m_dt_floor(dt_floor) {}

  // rates: global maxima; t: current time; t_event: the next instant the step must land on, of kind
  // event (Limit::sample or Limit::cycle_end). Counts the winning limit.
  StepChoice choose(const Rates& rates, double t, double t_event, Limit event);
  // The physical step alone (no event, no counting).
  double physical_dt(const Rates& rates, Limit* which = nullptr) const;

  // A step counted under `from` was taken as `to` (a rejected step redone smaller: Limit::retry).
  void recount(Limit from, Limit to) {
    --m_counts[int(from)];
    ++m_counts[int(to)];
  }
  const std::array<std::uint64_t, int(Limit::count)>& counts() const { return m_counts; }
  std::array<std::uint64_t, int(Limit::count)>& counts() { return m_counts; }  // restored from checkpoints
  std::string summary() const;                                                 // "advective 52%, viscous 31%, ..."

 private:
  double m_cfl, m_fcool, m_dt_max, m_dt_floor;
  std::array<std::uint64_t, int(Limit::count)> m_counts{};
};

}  // namespace continuum
