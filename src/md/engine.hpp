#pragma once
// Event-driven dynamics of inelastic hard spheres under gravity: the event core of shaker-md.
//
// Physics (seed paper §II.A; physics.md §B): identical frictionless spheres, sigma = m = g = 1, binary
// instantaneous collisions with normal restitution e(v_n) (md/restitution.hpp), a bottom plate
// (sinusoidal or fixed, md/plate.hpp), a flat ceiling, periodic in x and y. For the gas tests the box
// can instead be periodic in z with gravity off.
//
// Free flight is exact and lazy: a particle stores (r, v, t) at its last real event (collision) and is
// at r + v tau - g tau^2/2 z at t + tau. Positions are never advanced by bookkeeping: cell crossings
// change only the cell (and an image count across the periodic boundary), so they cannot change a
// trajectory.
//
// Events and scheduling (Smallenburg, arXiv:2201.01100: one event per particle): each particle holds
// only its earliest predicted event -- a pair collision (partner and the partner's collision count at
// prediction time), a plate or ceiling contact, or the crossing of a wall of its cell -- and one
// global tournament tree orders the particles by that time. A popped pair event whose partner has
// collided since is stale: the particle is re-predicted (scan of the 27 neighbour cells). A pair can
// only collide when both are in neighbouring cells, and each particle re-predicts at every change of
// its trajectory or cell, so the earliest event of the system is always in the tree.
//
// Every prediction is a pure function of the particles' stored states (pair times are computed from
// the later of the two time stamps, plate contacts from the particle's own stamp), so the time of an
// event does not depend on when it was predicted: rebuilding the queue from the state (restart) gives
// the same trajectory, bit for bit, and later a subdomain with halo copies will predict the same times
// as one rank does. Ties in time are broken by (type, global ids).
//
// Round-off (Bannerman et al., Comput. Part. Mech. 1, 191 (2014)): a pair is predicted only while it
// approaches (r.v < 0); an overlapping approaching pair collides at once; a receding one is ignored,
// so a pair at |r| = sigma(1 - 1e-16) neither tunnels nor re-collides. The quadratic is solved as
// tau = c / (-b + sqrt(b^2 - a c)) (no cancellation). Plate contacts are bracketed (never missed,
// never late); a particle a few ulp below the plate at its contact is put back on it (counted).
//
// Zeno / resting contact (physics.md §B; validation.md A5): even the velocity-dependent restitution
// gives infinitely many plate contacts in finite time for a particle or a layer resting on the plate.
// Rule: a plate contact whose plate-relative rebound speed e(u) u would be below v_rest leaves at
// exactly v_rest relative to the plate. A resting particle then makes micro-hops of height
// <= v_rest^2 / (2 g) and period >= 2 v_rest / (g (1 + Gamma)) instead of a Zeno sequence; between
// two plate contacts all relative motions are linear (same gravity), so this bounds the event rate of a
// resting layer too, with pairs kept from collapse by e(v) -> 1. The energy it injects is tallied as
// plate work. Optional TC rule (Luding & McNamara, Granular Matter 1, 113 (1998)): a collision of a
// particle whose previous collision was less than tc ago is elastic. Riding (v_freeze): a contact with
// the plate, or with a particle that rides it, at which the particle arrives or leaves slower than
// v_freeze relative to the plate while the plate pushes (a_p > -g) makes it ride the plate rigidly; all
// riding particles leave together when a_p reaches -g (for Gamma <= 1 never), so a layer resting on the
// plate costs no events beyond its cell crossings. docs/md.md: measured effects of all three rules.
//
// Parallel extension (later): the engine advances one subdomain; today one rank owns every cell and
// the periodic images are reached by image shifts. Physics never touches MPI.
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "md/cell_grid.hpp"
#include "md/event_queue.hpp"
#include "md/plate.hpp"
#include "md/restitution.hpp"
#include "md/vec3.hpp"

namespace md {

enum class Bottom { plate, periodic };  // periodic: full periodic 3D box, no plate, no ceiling

struct EngineConfig {
  double lx = 42, ly = 42;
  double lz = 200;  // ceiling height [sigma] (lab frame), or the z period when bottom = periodic
  Bottom bottom = Bottom::plate;
  Plate plate;           // bottom = plate
  bool ceiling = true;   // bottom = plate: a hard flat wall at z = lz
  double gravity = 1.0;  // g [g]: 1, or 0 (only with bottom = periodic)
  Restitution pair;      // pair restitution law
  Restitution wall;      // plate and ceiling restitution law
  double tc = 0;         // TC rule: collisions within tc of a particle's previous one are elastic (0: off)
  // Resting contact (Zeno cure at the plate): a plate contact whose plate-relative rebound speed would be
  // below v_rest leaves the plate at v_rest relative to it (0: off).
  double v_rest = 0;
  // Riding the plate (the resting layer without its Zeno cost; docs/md.md "Resting contact"): a contact
  // with the plate, or with a particle that rides it, that leaves a particle slower than v_freeze
  // relative to the plate (all components) while the plate's acceleration is above -g, makes it ride the
  // plate rigidly until the plate's deceleration exceeds g (0: off).
  double v_freeze = 0;
  // Smallest cell edge [sigma]. Cells are half-open, so particles in cells that are not neighbours are
  // farther apart than sigma; a particle misplaced by a few ulp is caught by the overlap rule.
  double min_cell = 1.0 + 1e-6;
  bool validate = false;  // debug: check each event (time order, overlaps, plate) and throw on failure
  QueueKind queue = QueueKind::tournament;  // global priority structure (speed only)
  bool plate_bound = true;  // defer exact plate searches behind a lower bound (speed only; benchmarks turn it off)
  // Prefetch hints in a prediction for the particle's own records (wall prediction, id, event, queue
  // path) and the best partner's count and id (speed only; benchmarks turn it off).
  bool prefetch_hints = true;
};

// plate_bound: a guaranteed lower bound of the plate contact time; when it is a particle's earliest
// event the exact contact is computed then (bookkeeping: it changes no trajectory).
// detach: the plate's deceleration reaches g, every riding particle flies off (one event for all).
enum class EventType : std::uint8_t {
  none = 0,
  pair = 1,
  plate = 2,
  ceiling = 3,
  cross = 4,
  plate_bound = 5,
  detach = 6
};

// Counts of processed events since construction (or restore).
struct EventCounters {
  std::uint64_t pair = 0, plate = 0, ceiling = 0, cross = 0;
  std::uint64_t stale = 0;         // popped pair events whose partner had collided since
  std::uint64_t tc_elastic = 0;    // collisions made elastic by the TC rule
  std::uint64_t rests = 0;         // plate contacts that left at the resting speed v_rest
  std::uint64_t fixes = 0;         // particles put back on the plate/ceiling after round-off (< 1e-12 sigma)
  std::uint64_t clamped = 0;       // predictions earlier than now (round-off), executed now
  std::uint64_t plate_solves = 0;  // exact plate-contact searches (the rest were deferred by the bound)
  std::uint64_t bound_events = 0;  // plate-bound events that led to an exact search
  std::uint64_t freezes = 0;       // particles that started to ride the plate
  std::uint64_t detaches = 0;      // detach events (all riding particles fly off)
  std::uint64_t ride_searches = 0, ride_steps = 0;  // contact searches of a free with a riding particle, their steps
  std::uint64_t total() const { return pair + plate + ceiling + cross + stale + bound_events; }
};

// Energy bookkeeping (per unit mass; exact identities: kinetic + potential energy change = plate work
// - dissipation). `plate_impulse` is the total vertical momentum the plate gave the particles.
struct EnergyTally {
  double plate_work = 0, plate_dissipated = 0, pair_dissipated = 0, ceiling_dissipated = 0;
  double plate_impulse = 0;
  double ceiling_impulse = 0;  // vertical momentum given by the ceiling (negative)
  double pair_virial = 0;      // sum over pair collisions of |impulse| * distance (virial pressure, A3)
  double dissipated() const { return plate_dissipated + pair_dissipated + ceiling_dissipated; }
};

// Complete dynamic state of one particle, as stored in checkpoints (global id order).
struct ParticleRecord {
  std::uint64_t id = 0;
  double x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, t = 0;  // state at the last real event (stamp frame)
  std::uint32_t count = 0;                                    // real events so far
  std::int32_t cell = 0;
  std::int8_t img[3] = {0, 0, 0};  // periodic crossings since the stamp
  std::uint8_t frozen = 0;         // 1: rides the plate since t (z = z + z_p(t') - z_p(t), v = z_p'(t'))
};

// Every stored field equal: the bit-for-bit comparisons of restarts (tests) and speed variants (bench).
inline bool same_state(const ParticleRecord& a, const ParticleRecord& b) {
  return a.id == b.id && a.x == b.x && a.y == b.y && a.z == b.z && a.vx == b.vx && a.vy == b.vy && a.vz == b.vz &&
         a.t == b.t && a.count == b.count && a.cell == b.cell && a.img[0] == b.img[0] && a.img[1] == b.img[1] &&
         a.img[2] == b.img[2] && a.frozen == b.frozen;
}

struct StateCheck {
  double min_distance = 1e300;   // smallest pair distance [sigma]
  double min_plate_gap = 1e300;  // smallest z - sigma/2 - z_p [sigma]
  std::size_t overlaps = 0;      // pairs closer than 1 - tol
  std::size_t below_plate = 0;   // particles below the plate by more than tol
  std::size_t wrong_cell = 0;    // particles outside their cell by more than tol
};

class Engine {
 public:
  explicit Engine(const EngineConfig& cfg);

  // Fresh particles at time t (ids 0..n-1 in order; positions wrapped into the box, z inside it).
  void set_particles(std::span<const Vec3> r, std::span<const Vec3> v, double t);
  // Exact state from a checkpoint (records in id order).
  void restore(std::span<const ParticleRecord> records);
  std::vector<ParticleRecord> records() const;
  // Predicts every particle's event and builds the queue; the engine's clock starts at `now`.
  void start(double now);

  // Processes every event earlier than t_end, in time order; afterwards now() = t_end.
  void advance_to(double t_end);
  // Re-indexes the particles in cell order (memory locality of the neighbour scans) and rebuilds the
  // queue. Predictions are pure functions of the states and ties are broken by global id, so this
  // changes no trajectory; the driver calls it at system events (cycle boundaries). Also valid before
  // start() (then only the indexing changes).
  void reorder();
  // Processes exactly `n` events (tests).
  void step(std::uint64_t n);

  double now() const { return m_now; }
  std::size_t size() const { return m_p.size(); }
  const EngineConfig& config() const { return m_cfg; }
  const CellGrid& grid() const { return m_grid; }
  const EventCounters& counters() const { return m_stats; }
  const EnergyTally& tally() const { return m_tally; }
  void reset_counters() { m_stats = {}; }
  // Resumes the counters and tallies of a checkpoint, so that sums continue in the same order as in the
  // unbroken run (bit-identical results files).
  void restore_accumulators(const EventCounters& c, const EnergyTally& t) {
    m_stats = c;
    m_tally = t;
  }

  // Particle i at time t (t not earlier than its last event): position wrapped into the box, velocity.
  // Local index i is transient (reorder()); id(i) is the particle's permanent global id.
  Vec3 position(std::size_t i, double t) const;
  Vec3 velocity(std::size_t i, double t) const;
  std::uint64_t id(std::size_t i) const { return m_id[i]; }
  // Local index of the particle with global id `id`. Reductions over particles run in id order (not in
  // the transient local order), so their round-off does not depend on the indexing.
  std::size_t local(std::uint64_t id) const { return m_local[id]; }
  double stamp(std::size_t i) const { return m_p[i].t; }
  bool riding(std::size_t i) const { return m_p[i].frozen != 0; }
  std::size_t riding_count() const { return m_n_frozen; }
  std::uint32_t collisions_of(std::size_t i) const { return m_count[i]; }

  // Sums over particles at time t >= every stamp, in global id order.
  double kinetic_energy(double t) const;
  double potential_energy(double t) const;
  Vec3 momentum(double t) const;

  // Full O(N) state check at time t (cell-list neighbour search).
  StateCheck check_state(double t, double tol = 1e-10) const;
  std::size_t memory_bytes() const;

 private:
  // Everything the neighbour scan reads of a candidate, in one cache line.
  struct alignas(64) Particle {
    double x, y, z, vx, vy, vz, t;  // state at the last real event, in the stamp frame
    std::int32_t next;              // next particle in the same cell (-1: last)
    std::int8_t img[3];             // periodic-boundary crossings since the stamp (image count)
    std::uint8_t frozen;            // rides the plate: (x, y, z) at t, then z + z_p(t') - z_p(t)
  };
  struct Event {
    double time = never;
    std::int32_t partner = -1;
    std::uint32_t partner_count = 0;
    EventType type = EventType::none;
    std::uint8_t dir = 0;  // crossing: 2 axis + (1 if towards +)
  };
  struct Wall {
    double time = never;
    EventType type = EventType::none;
  };

  void predict(int i);
  void compute_wall(int i);
  void exact_plate(int i);
  double crossing(int i, std::uint8_t& dir) const;
  // Collision time of a pair (never if none), exact unless it is certainly later than `limit`.
  [[gnu::always_inline]] inline double pair_time(const Particle& a, const Particle& b, double sx, double sy, double sz,
                                                 double limit) const;
  void bring_to_now(int i);
  // Riding particles (v_freeze > 0).
  double ride_z(const Particle& p, double t) const { return p.z + (m_cfg.plate.z(t) - m_cfg.plate.z(p.t)); }
  double ride_pair_time(const Particle& a, const Particle& b, double sx, double sy, double sz, double limit);
  double ride_crossing(int i, std::uint8_t& dir) const;
  double detach_time(double after) const;
  bool may_freeze(double speed) const;
  // Floor of the receding normal speed after a contact with a riding particle: v_rest, or 1e-6 if off.
  double ride_rest_speed() const { return std::max(m_cfg.v_rest, 1e-6); }
  void freeze(int i);
  void settle_riding(double t);
  void detach_all();
  void do_pair_riding(int i, int j);
  void do_pair(int i, int j);
  void link(int i, int c);
  void unlink(int i, int c);
  void do_wall(int i, EventType type);
  void do_cross(int i, std::uint8_t dir);
  double restitution_pair(double vn, double ta, double tb);
  std::uint64_t tie_key(int i, const Event& e) const;
  void check_event(int i, int j) const;
  // Calls f(l, d) for every particle l != k in the 27 cells around k's cell, d = the minimum-image
  // separation r_l - r_k of the positions r (validation code: check_event, check_state).
  template <class Position, class F>
  void for_neighbours(int k, const Position& r, F&& f) const;
  void index_ids();

  EngineConfig m_cfg;
  CellGrid m_grid;
  double m_lx, m_ly, m_lz, m_g;
  std::vector<Particle> m_p;
  std::vector<std::uint32_t> m_count;  // real events of each particle (stale-event detection)
  std::vector<std::int32_t> m_cell;    // cell of each particle
  std::vector<std::int32_t> m_prev;    // previous particle in the same cell (-1: first)
  std::vector<Event> m_event;
  std::vector<Wall> m_wall;
  std::vector<std::uint64_t> m_id;
  std::vector<std::uint32_t> m_local;  // global id -> local index
  std::vector<std::uint32_t> m_order;  // reorder() scratch
  std::vector<int> m_freed;            // detach_all() scratch
  EventQueue m_queue;
  double m_now = 0;
  double m_last_event = -1e300;
  std::size_t m_n_frozen = 0;  // riding particles
  double m_frozen_since = 0;   // the plate's work on them is in m_tally up to this time
  EventCounters m_stats;
  EnergyTally m_tally;
};

}  // namespace md
