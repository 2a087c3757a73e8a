#include "md/engine.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"
#include "md/collision.hpp"

namespace md {

namespace {

constexpr std::uint64_t id_mask = (std::uint64_t{1} << 31) - 1;

std::uint64_t pair_key(std::uint64_t a, std::uint64_t b) {
  if (a > b) std::swap(a, b);
  return ((a & id_mask) << 31) | (b & id_mask);  // type 0 in the top bits
}
std::uint64_t single_key(unsigned type, std::uint64_t a) {
  return (std::uint64_t{type} << 62) | (a & id_mask);
}

// Minimum image of a separation along a periodic direction of length l.
double min_image(double d, double l) {
  if (d > 0.5 * l) return d - l;
  if (d < -0.5 * l) return d + l;
  return d;
}

}  // namespace

Engine::Engine(const EngineConfig& cfg)
    : m_cfg(cfg), m_lx(cfg.lx), m_ly(cfg.ly), m_lz(cfg.lz), m_g(cfg.gravity), m_queue(cfg.queue) {
  if (cfg.bottom == Bottom::plate && !(cfg.gravity > 0))
    throw core::Error("md: a box with a plate needs gravity > 0 (use the periodic box without gravity)");
  if (cfg.bottom == Bottom::periodic && cfg.gravity != 0) throw core::Error("md: a box periodic in z needs gravity 0");
}

void Engine::set_particles(std::span<const Vec3> r, std::span<const Vec3> v, double t) {
  if (r.size() != v.size()) throw core::Error("md: positions and velocities differ in length", false);
  if (r.size() >= (std::size_t{1} << 31)) throw core::Error("md: too many particles", false);
  const std::size_t n = r.size();
  if (!std::isfinite(t)) throw core::Error("md: start time is not finite", false);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(r[i].x + r[i].y + r[i].z + v[i].x + v[i].y + v[i].z))
      throw core::Error("md: particle " + std::to_string(i) + " has a non-finite position or velocity", false);
  m_grid = CellGrid(m_lx, m_ly, m_lz, m_cfg.bottom == Bottom::periodic, m_cfg.min_cell);
  m_p.assign(n, Particle{});
  m_count.assign(n, 0);
  m_cell.assign(n, 0);
  m_prev.assign(n, -1);
  m_id.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Particle& p = m_p[i];
    p.x = r[i].x - m_lx * std::floor(r[i].x / m_lx);
    p.y = r[i].y - m_ly * std::floor(r[i].y / m_ly);
    p.z = m_cfg.bottom == Bottom::periodic ? r[i].z - m_lz * std::floor(r[i].z / m_lz) : r[i].z;
    p.vx = v[i].x;
    p.vy = v[i].y;
    p.vz = v[i].z;
    p.t = t;
    p.next = -1;
    p.img[0] = p.img[1] = p.img[2] = 0;
    p.frozen = 0;
    m_cell[i] = m_grid.cell_of(p.x, p.y, p.z);
    m_id[i] = i;
  }
  for (std::size_t i = n; i-- > 0;) link(static_cast<int>(i), m_cell[i]);  // lists in index order
  index_ids();
  m_n_frozen = 0;
  m_now = t;
}

void Engine::index_ids() {
  m_local.resize(m_id.size());
  for (std::size_t i = 0; i < m_id.size(); ++i) m_local[m_id[i]] = static_cast<std::uint32_t>(i);
}

void Engine::reorder() {
  // In place, with persistent scratch: a run re-indexes every cycle, and fresh copies of every array
  // each time fragment the heap (measured: the resident size grew by ~0.5 KB per particle over ten
  // cycles of a 42^2 run).
  const std::size_t n = m_p.size();
  m_order.resize(n);
  for (std::size_t i = 0; i < n; ++i) m_order[i] = static_cast<std::uint32_t>(i);
  // (cell, id) keys are unique: an unstable in-place sort gives a unique order.
  std::sort(m_order.begin(), m_order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return m_cell[a] != m_cell[b] ? m_cell[a] < m_cell[b] : m_id[a] < m_id[b];
  });
  const bool started = m_wall.size() == n;
  // new[k] = old[order[k]], following the cycles of the permutation; m_prev is free scratch here (the
  // lists are rebuilt below) and marks the visited positions.
  std::fill(m_prev.begin(), m_prev.end(), 0);
  for (std::size_t start = 0; start < n; ++start) {
    if (m_prev[start]) continue;
    const Particle p0 = m_p[start];
    const std::uint32_t c0 = m_count[start];
    const std::int32_t cell0 = m_cell[start];
    const std::uint64_t id0 = m_id[start];
    const Wall w0 = started ? m_wall[start] : Wall{};
    std::size_t k = start;
    for (;;) {
      m_prev[k] = 1;
      const std::size_t src = m_order[k];
      if (src == start) {
        m_p[k] = p0, m_count[k] = c0, m_cell[k] = cell0, m_id[k] = id0;
        if (started) m_wall[k] = w0;  // cached wall predictions move with their particles
        break;
      }
      m_p[k] = m_p[src], m_count[k] = m_count[src], m_cell[k] = m_cell[src], m_id[k] = m_id[src];
      if (started) m_wall[k] = m_wall[src];
      k = src;
    }
  }
  index_ids();
  m_grid.clear();
  for (std::size_t k = n; k-- > 0;) link(static_cast<int>(k), m_cell[k]);  // lists in index order
  if (!started) return;                                                    // before start(): nothing is scheduled yet
  m_event.assign(n, Event{});
  m_queue.reset(static_cast<int>(n));
  for (std::size_t k = 0; k < n; ++k) predict(static_cast<int>(k));
}

void Engine::restore(std::span<const ParticleRecord> records) {
  const std::size_t n = records.size();
  m_grid = CellGrid(m_lx, m_ly, m_lz, m_cfg.bottom == Bottom::periodic, m_cfg.min_cell);
  m_p.assign(n, Particle{});
  m_count.assign(n, 0);
  m_cell.assign(n, 0);
  m_prev.assign(n, -1);
  m_id.resize(n);
  m_n_frozen = 0;
  double latest = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const ParticleRecord& q = records[i];
    if (q.id != i) throw core::Error("md: checkpoint particles are not in id order", false);
    // (stored in id order; the driver may reorder() afterwards)
    Particle& p = m_p[i];
    p = Particle{q.x, q.y, q.z, q.vx, q.vy, q.vz, q.t, -1, {q.img[0], q.img[1], q.img[2]}, q.frozen};
    if (q.frozen) ++m_n_frozen;
    m_count[i] = q.count;
    m_cell[i] = q.cell;
    m_id[i] = q.id;
    latest = std::max(latest, q.t);
  }
  for (std::size_t i = n; i-- > 0;) link(static_cast<int>(i), m_cell[i]);
  index_ids();
  m_now = latest;
}

std::vector<ParticleRecord> Engine::records() const {
  std::vector<ParticleRecord> out(m_p.size());
  for (std::size_t i = 0; i < m_p.size(); ++i) {
    const Particle& p = m_p[i];
    ParticleRecord& q = out[m_id[i]];  // global id order
    q.id = m_id[i];
    q.x = p.x, q.y = p.y, q.z = p.z, q.vx = p.vx, q.vy = p.vy, q.vz = p.vz, q.t = p.t;
    q.count = m_count[i];
    q.cell = m_cell[i];
    for (int a = 0; a < 3; ++a) q.img[a] = p.img[a];
    q.frozen = p.frozen;
  }
  return out;
}

void Engine::start(double now) {
  m_now = now;
  m_last_event = now;
  m_frozen_since = now;  // the plate's work on riding particles is accounted up to here
  const int n = static_cast<int>(m_p.size());
  m_event.assign(n, Event{});
  m_wall.assign(n, Wall{});
  m_queue.reset(n);
  for (int i = 0; i < n; ++i) compute_wall(i);
  for (int i = 0; i < n; ++i) predict(i);
}

// ---------------------------------------------------------------------------------------------------
// Predictions (pure functions of the stored states).

inline double Engine::pair_time(const Particle& a, const Particle& b, double sx, double sy, double sz,
                                double limit) const {
  // Relative motion from the later of the two stamps (pure: independent of when it is evaluated).
  const double g = m_g;
  double rx, ry, rz, vz;
  if (b.t >= a.t) {
    const double da = b.t - a.t;
    rx = b.x - (a.x + a.vx * da) + sx;
    ry = b.y - (a.y + a.vy * da) + sy;
    rz = b.z - (a.z + a.vz * da - 0.5 * g * da * da) + sz;
    vz = b.vz - (a.vz - g * da);
  } else {
    const double db = a.t - b.t;
    rx = (b.x + b.vx * db) - a.x + sx;
    ry = (b.y + b.vy * db) - a.y + sy;
    rz = (b.z + b.vz * db - 0.5 * g * db * db) - a.z + sz;
    vz = (b.vz - g * db) - a.vz;
  }
  const double t = std::max(a.t, b.t);
  const double vx = b.vx - a.vx, vy = b.vy - a.vy;
  const double bb = rx * vx + ry * vy + rz * vz;
  if (bb >= 0) return never;  // receding (or tangential): no collision, even if overlapping by round-off
  const double c = rx * rx + ry * ry + rz * rz - 1.0;
  if (c <= 0) return t;  // overlapping and approaching: collide at once (Bannerman et al. 2014)
  // tau = c / (-b + sqrt(b^2 - a c)) >= c / (-2 b): a pair that cannot beat `limit` needs no sqrt.
  if (c > -2.0 * bb * (limit - t)) return never;
  const double aa = vx * vx + vy * vy + vz * vz;
  const double disc = bb * bb - aa * c;
  if (disc <= 0) return never;
  return t + c / (-bb + std::sqrt(disc));
}

void Engine::compute_wall(int i) {
  // Ceiling (cheap, exact) and a lower bound of the plate contact: the exact plate search is deferred
  // until the bound is the particle's earliest event, which for most particles of the layer it never
  // is (they collide with a neighbour first). The bound: h = z - 1/2 - z_p has h'' >= -(g + A w^2),
  // so h > 0 before the root of h0 + h1 tau - (g + A w^2) tau^2 / 2; and the plate is never above 2A.
  Wall w;
  if (m_p[i].frozen) {  // rides the plate: no plate or ceiling contact, only the detachment
    m_wall[i] = Wall{detach_time(m_p[i].t), EventType::detach};
    return;
  }
  if (m_cfg.bottom == Bottom::plate) {
    const Particle& p = m_p[i];
    const Plate& pl = m_cfg.plate;
    if (pl.motion() == PlateMotion::fixed || !m_cfg.plate_bound) {
      w.time = pl.first_contact(p.z, p.vz, p.t, m_g, 0.5);
      w.type = EventType::plate;
      ++m_stats.plate_solves;
    } else {
      const double h0 = p.z - 0.5 - pl.z(p.t);
      double tau = 0;
      if (h0 > 0) {
        const double h1 = p.vz - pl.v(p.t);
        const double M = m_g + pl.amplitude() * pl.omega() * pl.omega();
        tau = (h1 + std::sqrt(h1 * h1 + 2.0 * M * h0)) / M;
        const double dtop = p.z - 0.5 - 2.0 * pl.amplitude();  // above the plate's highest point
        if (dtop > 0) {
          const double sq = std::sqrt(p.vz * p.vz + 2.0 * m_g * dtop);
          const double ttop = p.vz >= 0 ? (p.vz + sq) / m_g : 2.0 * dtop / (sq - p.vz);
          tau = std::max(tau, ttop);
        }
      }
      w.time = p.t + tau;
      w.type = EventType::plate_bound;
    }
    if (m_cfg.ceiling && p.vz > 0) {
      // Upward contact with the ceiling, before the apex: the earlier root of d - vz tau + g tau^2/2 = 0.
      const double d = m_lz - 0.5 - p.z;
      const double q = p.vz * p.vz - 2.0 * m_g * d;
      if (d <= 0 || q >= 0) {
        const double tc = d <= 0 ? p.t : p.t + 2.0 * d / (p.vz + std::sqrt(std::max(q, 0.0)));
        if (tc < w.time) w = Wall{tc, EventType::ceiling};
      }
    }
  }
  m_wall[i] = w;
}

void Engine::exact_plate(int i) {
  const Particle& p = m_p[i];
  ++m_stats.plate_solves;
  const double t = m_cfg.plate.first_contact(p.z, p.vz, p.t, m_g, 0.5);
  m_wall[i] = Wall{t, EventType::plate};
}

double Engine::crossing(int i, std::uint8_t& dir) const {
  if (m_p[i].frozen) return ride_crossing(i, dir);
  const Particle& p = m_p[i];
  int ix, iy, iz;
  m_grid.decode(m_cell[i], ix, iy, iz);
  double best = never;
  // Horizontal (and periodic z): linear motion; boundaries in the particle's stamp frame.
  auto linear = [&](double x, double v, long k, int n, int axis, auto bfun) {
    if (v > 0) {
      const double t = p.t + (bfun(k + 1 + static_cast<long>(p.img[axis]) * n) - x) / v;
      if (t < best) best = t, dir = static_cast<std::uint8_t>(2 * axis + 1);
    } else if (v < 0) {
      const double t = p.t + (bfun(k + static_cast<long>(p.img[axis]) * n) - x) / v;
      if (t < best) best = t, dir = static_cast<std::uint8_t>(2 * axis);
    }
  };
  linear(p.x, p.vx, ix, m_grid.nx(), 0, [&](long k) { return m_grid.bx(k); });
  linear(p.y, p.vy, iy, m_grid.ny(), 1, [&](long k) { return m_grid.by(k); });
  if (m_g == 0) {
    if (m_grid.periodic_z()) {
      linear(p.z, p.vz, iz, m_grid.nz(), 2, [&](long k) { return m_grid.bz(k); });
    } else {
      if (p.vz > 0 && iz + 1 < m_grid.nz()) {
        const double t = p.t + (m_grid.bz(iz + 1) - p.z) / p.vz;
        if (t < best) best = t, dir = 5;
      } else if (p.vz < 0 && iz > 0) {
        const double t = p.t + (m_grid.bz(iz) - p.z) / p.vz;
        if (t < best) best = t, dir = 4;
      }
    }
  } else {
    // Parabola: each level is crossed once rising (before the apex) and once falling (after it).
    const double g = m_g;
    const double t_apex = p.t + p.vz / g;
    bool up = false;
    if (m_now < t_apex && iz + 1 < m_grid.nz()) {
      const double d = m_grid.bz(iz + 1) - p.z;
      const double q = p.vz * p.vz - 2.0 * g * d;
      if (q > 0) {
        double t = d <= 0 ? p.t : p.t + 2.0 * d / (p.vz + std::sqrt(q));
        t = std::min(t, t_apex);
        up = true;
        if (t < best) best = t, dir = 5;
      }
    }
    if (!up && iz > 0) {
      const double d = p.z - m_grid.bz(iz);
      const double sq = std::sqrt(std::max(p.vz * p.vz + 2.0 * g * d, 0.0));
      double tau = p.vz >= 0 ? (p.vz + sq) / g : 2.0 * d / (sq - p.vz);
      double t = std::max(p.t + tau, t_apex);
      if (t < best) best = t, dir = 4;
    }
  }
  return best;
}

std::uint64_t Engine::tie_key(int i, const Event& e) const {
  switch (e.type) {
    case EventType::pair:
      return pair_key(m_id[i], m_id[e.partner]);
    case EventType::plate:
    case EventType::ceiling:
      return single_key(1, m_id[i]);
    case EventType::cross:
    case EventType::plate_bound:
      return single_key(2, m_id[i]);
    case EventType::detach:
      return single_key(0, 0);  // all riding particles detach at once: the first one found does it
    default:
      return single_key(3, m_id[i]);
  }
}

void Engine::predict(int i) {
  const Particle& p = m_p[i];
  // The particle's own wall prediction and id are read after the neighbour gathering (pass 1 below):
  // at 126^2 they are cache misses, which now overlap with it.
  const bool hints = m_cfg.prefetch_hints;
  if (hints) {
    __builtin_prefetch(&m_wall[i]);
    __builtin_prefetch(&m_id[i]);
    __builtin_prefetch(&m_event[i], 1);
    m_queue.prefetch(i);
  }
  std::uint8_t dir = 0;
  const double tx = crossing(i, dir);

  const int nx = m_grid.nx(), ny = m_grid.ny(), nz = m_grid.nz();
  const bool pz = m_grid.periodic_z();
  const int layers = pz ? nz : m_grid.allocated_layers();
  int ix, iy, iz;
  m_grid.decode(m_cell[i], ix, iy, iz);
  const int imx = p.img[0], imy = p.img[1], imz = p.img[2];
  int best_j = -1;
  // Pass 1: the non-empty neighbour cells and their image shifts. Their list heads are independent
  // loads, and the first particle of each is prefetched, so that the cache misses of a prediction
  // overlap instead of following one another (the scan is bound by memory latency).
  struct Neighbour {
    int head, sx, sy, sz;
  };
  Neighbour nb[27];
  int nn = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    int jz = iz + dz, sz = 0;
    if (pz) {
      if (jz < 0)
        jz += nz, sz = -1;
      else if (jz >= nz)
        jz -= nz, sz = 1;
    } else if (jz < 0 || jz >= layers) {
      continue;
    }
    for (int dy = -1; dy <= 1; ++dy) {
      int jy = iy + dy, sy = 0;
      if (jy < 0)
        jy += ny, sy = -1;
      else if (jy >= ny)
        jy -= ny, sy = 1;
      for (int dx = -1; dx <= 1; ++dx) {
        int jx = ix + dx, sx = 0;
        if (jx < 0)
          jx += nx, sx = -1;
        else if (jx >= nx)
          jx -= nx, sx = 1;
        const int h = m_grid.head(m_grid.index(jx, jy, jz));
        if (h < 0) continue;
        __builtin_prefetch(&m_p[h]);
        nb[nn++] = Neighbour{h, sx, sy, sz};
      }
    }
  }
  Event best;
  best.time = m_wall[i].time;
  best.type = m_wall[i].type;
  if (tx < best.time) best = Event{tx, -1, 0, EventType::cross, dir};
  // Pass 2: pair times.
  for (int k = 0; k < nn; ++k) {
    const int sx = nb[k].sx, sy = nb[k].sy, sz = nb[k].sz;
    for (int j = nb[k].head; j >= 0;) {
      const Particle& q = m_p[j];
      if (q.next >= 0) __builtin_prefetch(&m_p[q.next]);
      if (j != i && !(p.frozen & q.frozen)) {  // two riding particles never collide
        const int nx_ = sx - q.img[0] + imx, ny_ = sy - q.img[1] + imy, nz_ = sz - q.img[2] + imz;
        double t;
        if (p.frozen | q.frozen) {
          // (b - a) + s with a the free one: s as for (p, q) when q rides, reversed when p does.
          t = q.frozen ? ride_pair_time(p, q, nx_ * m_lx, ny_ * m_ly, nz_ * m_lz, best.time)
                       : ride_pair_time(q, p, -nx_ * m_lx, -ny_ * m_ly, -nz_ * m_lz, best.time);
        } else {
          t = (nx_ | ny_ | nz_) == 0 ? pair_time(p, q, 0.0, 0.0, 0.0, best.time)
                                     : pair_time(p, q, nx_ * m_lx, ny_ * m_ly, nz_ * m_lz, best.time);
        }
        if (t < best.time) {
          best.time = t;
          best.type = EventType::pair;
          best_j = j;
          // The partner's collision count and id are read once the scan is done (misses at 126^2).
          if (hints) {
            __builtin_prefetch(&m_count[j]);
            __builtin_prefetch(&m_id[j]);
          }
        } else if (t == best.time && t != never) {
          const Event cand{t, j, 0, EventType::pair, 0};
          Event cur = best;
          cur.partner = best.type == EventType::pair ? best_j : -1;
          if (cur.type != EventType::pair || tie_key(i, cand) < tie_key(i, cur))
            best_j = j, best.type = EventType::pair;
        }
      }
      j = q.next;
    }
  }
  if (best.type == EventType::pair) {
    best.partner = best_j;
    best.partner_count = m_count[best_j];
    best.dir = 0;
  }
  if (best.time < m_now) {
    if (best.type == EventType::pair || best.type == EventType::plate) ++m_stats.clamped;
    best.time = m_now;
  }
  m_event[i] = best;
  m_queue.update(i, best.time, tie_key(i, best));
}

// ---------------------------------------------------------------------------------------------------
// Event execution.

void Engine::bring_to_now(int i) {
  Particle& p = m_p[i];
  if (p.frozen) {
    p.z = ride_z(p, m_now);
    p.vx = p.vy = 0;
    p.vz = m_cfg.plate.v(m_now);
    p.t = m_now;
    return;
  }
  const double dt = m_now - p.t;
  p.x = (p.x + p.vx * dt) - static_cast<double>(p.img[0]) * m_lx;
  p.y = (p.y + p.vy * dt) - static_cast<double>(p.img[1]) * m_ly;
  p.z = (p.z + p.vz * dt - 0.5 * m_g * dt * dt) - static_cast<double>(p.img[2]) * m_lz;
  p.vz = p.vz - m_g * dt;
  p.t = m_now;
  p.img[0] = p.img[1] = p.img[2] = 0;
}

double Engine::restitution_pair(double vn, double ta, double tb) {
  if (m_cfg.tc > 0 && (m_now - ta < m_cfg.tc || m_now - tb < m_cfg.tc)) {
    ++m_stats.tc_elastic;
    return 1.0;
  }
  return m_cfg.pair(vn);
}

void Engine::do_pair(int i, int j) {
  Particle& a = m_p[i];
  Particle& b = m_p[j];
  const double ta = a.t, tb = b.t;  // stamps before the update (TC rule)
  bring_to_now(i);
  bring_to_now(j);
  Vec3 r{b.x - a.x, b.y - a.y, b.z - a.z};
  r.x = min_image(r.x, m_lx);
  r.y = min_image(r.y, m_ly);
  if (m_grid.periodic_z()) r.z = min_image(r.z, m_lz);
  const double d = norm(r);
  const Vec3 n = (1.0 / d) * r;
  Vec3 va{a.vx, a.vy, a.vz}, vb{b.vx, b.vy, b.vz};
  const double vn = dot(vb - va, n);
  const double e = restitution_pair(std::fabs(vn), ta, tb);
  m_tally.pair_dissipated += collide_pair(va, vb, n, e);
  if (vn < 0) m_tally.pair_virial += 0.5 * (1.0 + e) * (-vn) * d;
  a.vx = va.x, a.vy = va.y, a.vz = va.z;
  b.vx = vb.x, b.vy = vb.y, b.vz = vb.z;
  ++m_count[i];
  ++m_count[j];
  ++m_stats.pair;
  compute_wall(i);
  compute_wall(j);
}

void Engine::do_wall(int i, EventType type) {
  Particle& p = m_p[i];
  const bool elastic = m_cfg.tc > 0 && m_now - p.t < m_cfg.tc;
  bring_to_now(i);
  double V = 0, normal = 1;
  if (type == EventType::plate) {
    const double zc = m_cfg.plate.z(m_now) + 0.5;
    if (p.z < zc) p.z = zc, ++m_stats.fixes;
    V = m_cfg.plate.v(m_now);
    ++m_stats.plate;
  } else {
    const double zc = m_lz - 0.5;
    if (p.z > zc) p.z = zc, ++m_stats.fixes;
    normal = -1;
    ++m_stats.ceiling;
  }
  const double u = std::fabs(p.vz - V);
  if (elastic) ++m_stats.tc_elastic;
  const double e = elastic ? 1.0 : m_cfg.wall(u);
  WallResult w = collide_wall(p.vz, V, e, normal);
  // Speeds relative to the plate on arrival and on departure: either below v_freeze makes it ride (a
  // slow arrival too: the TC rule may have made this contact elastic).
  const double vh2 = p.vx * p.vx + p.vy * p.vy;
  if (type == EventType::plate &&
      may_freeze(std::sqrt(std::min((p.vz - V) * (p.vz - V), (w.vz - V) * (w.vz - V)) + vh2))) {
    // Rides the plate from now on: the plate takes the particle's whole relative velocity (its
    // horizontal part too: counted as dissipated, like the vertical).
    m_tally.plate_work += (V - p.vz) * V;
    m_tally.plate_dissipated += 0.5 * ((p.vz - V) * (p.vz - V) + vh2);
    m_tally.plate_impulse += V - p.vz;
    ++m_count[i];
    freeze(i);
    return;
  }
  if (type == EventType::plate && m_cfg.v_rest > 0 && !(w.vz - V >= m_cfg.v_rest)) {
    // Resting contact: leave at v_rest relative to the plate (also when round-off made the particle
    // arrive without approaching, which would otherwise be found again at once).
    w.vz = V + m_cfg.v_rest;
    w.work = (w.vz - p.vz) * V;
    w.dissipated = 0.5 * (p.vz - V) * (p.vz - V) - 0.5 * m_cfg.v_rest * m_cfg.v_rest;
    ++m_stats.rests;
  }
  if (type == EventType::plate) {
    m_tally.plate_work += w.work;
    m_tally.plate_dissipated += w.dissipated;
    m_tally.plate_impulse += w.vz - p.vz;
  } else {
    m_tally.ceiling_dissipated += w.dissipated;
    m_tally.ceiling_impulse += w.vz - p.vz;
  }
  p.vz = w.vz;
  ++m_count[i];
  compute_wall(i);
}

void Engine::do_cross(int i, std::uint8_t dir) {
  Particle& p = m_p[i];
  int c[3];
  m_grid.decode(m_cell[i], c[0], c[1], c[2]);
  const int n[3] = {m_grid.nx(), m_grid.ny(), m_grid.nz()};
  const int axis = dir >> 1;
  const bool plus = dir & 1;
  const bool periodic = axis < 2 || m_grid.periodic_z();
  if (plus) {
    if (++c[axis] == n[axis]) {
      if (!periodic) throw core::Error("md: a particle left the top of the cell grid", false);
      c[axis] = 0, ++p.img[axis];
    }
  } else {
    if (--c[axis] < 0) {
      if (!periodic) throw core::Error("md: a particle left the bottom of the cell grid", false);
      c[axis] = n[axis] - 1, --p.img[axis];
    }
  }
  if (p.img[axis] == 127 || p.img[axis] == -128)
    throw core::Error("md: a particle crossed the periodic box 127 times without a collision", false);
  const int cell = m_grid.index(c[0], c[1], c[2]);
  unlink(i, m_cell[i]);
  link(i, cell);
  m_cell[i] = cell;
  ++m_stats.cross;
}

void Engine::link(int i, int c) {
  int& h = m_grid.head_ref(c);
  m_p[i].next = h;
  m_prev[i] = -1;
  if (h >= 0) m_prev[h] = i;
  h = i;
}

void Engine::unlink(int i, int c) {
  const int p = m_prev[i], n = m_p[i].next;
  if (p >= 0)
    m_p[p].next = n;
  else
    m_grid.head_ref(c) = n;
  if (n >= 0) m_prev[n] = p;
  m_p[i].next = m_prev[i] = -1;
}

void Engine::advance_to(double t_end) {
  if (t_end < m_now) throw core::Error("md: advance_to() into the past", false);
  for (;;) {
    const int i = m_queue.top();
    const Event ev = m_event[i];
    if (!(ev.time < t_end)) break;
    if (m_cfg.validate && ev.time < m_last_event)
      throw core::Error(
          "md: event time went backwards (" + std::to_string(ev.time) + " < " + std::to_string(m_last_event) + ")",
          false);
    m_now = m_last_event = ev.time;
    switch (ev.type) {
      case EventType::pair: {
        const int j = ev.partner;
        if (m_count[j] != ev.partner_count) {
          ++m_stats.stale;
          predict(i);
          break;
        }
        if (m_p[i].frozen | m_p[j].frozen)
          do_pair_riding(i, j);
        else
          do_pair(i, j);
        if (m_cfg.validate) check_event(i, j);
        predict(i);
        predict(j);
        break;
      }
      case EventType::detach:
        detach_all();
        break;
      case EventType::plate:
      case EventType::ceiling:
        do_wall(i, ev.type);
        if (m_cfg.validate) check_event(i, -1);
        predict(i);
        break;
      case EventType::cross:
        do_cross(i, ev.dir);
        predict(i);
        break;
      case EventType::plate_bound:
        ++m_stats.bound_events;
        exact_plate(i);
        predict(i);
        break;
      default:
        throw core::Error("md: an event of no type was scheduled", false);
    }
  }
  m_now = t_end;
  settle_riding(t_end);
}

void Engine::step(std::uint64_t n) {
  for (std::uint64_t k = 0; k < n; ++k) {
    const double t = m_event[m_queue.top()].time;
    if (t == never) return;
    advance_to(std::nextafter(t, never));
  }
}

// ---------------------------------------------------------------------------------------------------
// Riding the plate (v_freeze > 0; docs/md.md "Resting contact").
//
// A riding particle moves rigidly with the plate: stored (x, y, z) at its stamp t, at t' it is at
// (x, y, z + z_p(t') - z_p(t)) with velocity z_p'(t'). Its stamp changes only at real events (the
// freeze, a detachment), so every prediction stays a pure function of the stored states. It has no
// plate or ceiling contact and never meets another riding particle; it crosses cell levels in z with
// the plate (closed form), and a free particle meets it as it would meet a moving wall of spherical
// shape (ride_pair_time). All riding particles fly off together when the plate's acceleration falls to
// -g (phase asin(1/Gamma)), with the plate's velocity: from then on they move on one common parabola,
// so they have no relative motion and no contact among themselves until something hits them.

bool Engine::may_freeze(double speed) const {
  // Only while the plate pushes (a_p > -g): at a_p <= -g a particle at rest on it would leave it.
  return m_cfg.v_freeze > 0 && m_cfg.bottom == Bottom::plate && speed < m_cfg.v_freeze && m_cfg.plate.a(m_now) > -m_g;
}

void Engine::settle_riding(double t) {
  // The plate's work and impulse on the riding particles since m_frozen_since: each has the plate's
  // kinetic and potential energy change, V^2/2 + g z_p, and momentum change V + g t.
  if (m_n_frozen > 0 && t > m_frozen_since) {
    const Plate& pl = m_cfg.plate;
    const double v0 = pl.v(m_frozen_since), v1 = pl.v(t);
    const double n = static_cast<double>(m_n_frozen);
    m_tally.plate_work += n * ((0.5 * v1 * v1 + m_g * pl.z(t)) - (0.5 * v0 * v0 + m_g * pl.z(m_frozen_since)));
    m_tally.plate_impulse += n * ((v1 - v0) + m_g * (t - m_frozen_since));
  }
  m_frozen_since = t;
}

void Engine::freeze(int i) {
  // The caller has brought the particle to now and accounted the velocity change.
  settle_riding(m_now);
  Particle& p = m_p[i];
  p.vx = p.vy = 0;
  p.vz = m_cfg.plate.v(m_now);
  p.t = m_now;
  p.frozen = 1;
  ++m_n_frozen;
  ++m_stats.freezes;
  compute_wall(i);
}

double Engine::detach_time(double after) const {
  const Plate& pl = m_cfg.plate;
  if (pl.motion() == PlateMotion::fixed) return never;
  const double gamma = pl.amplitude() * pl.omega() * pl.omega() / m_g;
  if (!(gamma > 1)) return never;                          // the plate never decelerates faster than g
  return pl.next_at_phase(std::asin(1.0 / gamma), after);  // a_p = -A w^2 sin(theta) = -g, decreasing
}

void Engine::detach_all() {
  settle_riding(m_now);
  std::vector<int>& freed = m_freed;
  freed.clear();
  for (std::size_t k = 0; k < m_p.size(); ++k) {
    if (!m_p[k].frozen) continue;
    bring_to_now(static_cast<int>(k));  // on the plate's trajectory up to now: position and velocity now
    m_p[k].frozen = 0;
    ++m_count[k];
    freed.push_back(static_cast<int>(k));
  }
  m_n_frozen = 0;
  ++m_stats.detaches;
  for (const int k : freed) compute_wall(k);
  for (const int k : freed) predict(k);
}

double Engine::ride_crossing(int i, std::uint8_t& dir) const {
  // z(t) = z0 + z_p(t) - z_p(t0) reaches a cell level L when z_p(t) = L - z0 + z_p(t0), i.e.
  // sin(phase) = s: rising at phase asin(s), falling at pi - asin(s); |s| >= 1: never (at most touched
  // at a turning point).
  const Particle& p = m_p[i];
  const Plate& pl = m_cfg.plate;
  if (pl.motion() == PlateMotion::fixed) return never;
  int ix, iy, iz;
  m_grid.decode(m_cell[i], ix, iy, iz);
  const double base = pl.z(p.t) - p.z;
  double best = never;
  if (iz + 1 < m_grid.nz()) {
    const double s = (m_grid.bz(iz + 1) + base) / pl.amplitude() - 1.0;
    if (s > -1 && s < 1) {
      double theta = std::asin(s);
      if (theta < 0) theta += 2 * core::pi;
      const double t = pl.next_at_phase(theta, m_now);
      if (t < best) best = t, dir = 5;
    }
  }
  if (iz > 0) {
    const double s = (m_grid.bz(iz) + base) / pl.amplitude() - 1.0;
    if (s > -1 && s < 1) {
      const double t = pl.next_at_phase(core::pi - std::asin(s), m_now);
      if (t < best) best = t, dir = 4;
    }
  }
  return best;
}

double Engine::ride_pair_time(const Particle& a, const Particle& b, double sx, double sy, double sz, double limit) {
  // First contact of the free particle a with the riding particle b (image shift s added to b), as a
  // pure function of their states. f(t) = |h(t)|^2 + u(t)^2 - 1 with h the horizontal separation
  // (linear in t) and u = z_b - z_a (the plate's sinusoid minus a's parabola): |u''| <= g + A w^2 = M.
  // From a time with f > 0 the search steps to the first root of the lower bound
  // f + f' s - K s^2 / 2 (K >= |f''| on the step), so it never steps over a contact, and converges
  // like Newton's method from the safe side; it stops at f <= 1e-12 (a gap below 1e-12 sigma) while
  // approaching. Searched only while the horizontal separation is below sigma, before `limit` and
  // before a reaches z = 1/2 (where it would have met the plate's lowest point).
  ++m_stats.ride_searches;
  const Plate& pl = m_cfg.plate;
  const double g = m_g;
  const double t0 = std::max(a.t, b.t);
  const double da = t0 - a.t;
  const double ax = a.x + a.vx * da, ay = a.y + a.vy * da;
  const double hx0 = b.x + sx - ax, hy0 = b.y + sy - ay, wx = -a.vx, wy = -a.vy;
  const double zb_off = b.z - pl.z(b.t) + sz;  // z_b(t) = zb_off + z_p(t)
  // Horizontal window [t0 + tau1, t0 + tau2] where |h| <= 1.
  const double ww = wx * wx + wy * wy, hw = hx0 * wx + hy0 * wy, hh = hx0 * hx0 + hy0 * hy0;
  double tau1 = 0, tau2 = never;
  if (ww > 0) {
    const double disc = hw * hw - ww * (hh - 1.0);
    if (disc < 0) return never;
    const double sq = std::sqrt(disc);
    tau2 = (-hw + sq) / ww;
    if (tau2 < 0) return never;
    tau1 = std::max(0.0, (-hw - sq) / ww);
  } else if (hh > 1.0) {
    return never;
  }
  // a at z = 1/2 (the plate's lowest contact height) ends the search.
  const double za0 = a.z + a.vz * da - 0.5 * g * da * da, va0 = a.vz - g * da;
  const double t_low = t0 + (va0 + std::sqrt(std::max(0.0, va0 * va0 + 2.0 * g * (za0 - 0.5)))) / g;
  const double t_end = std::min({limit, t0 + tau2, t_low});
  const double M = g + pl.amplitude() * pl.omega() * pl.omega();
  const double ride_floor = ride_rest_speed();  // df = 2 |r| x the receding normal speed
  double t = t0 + tau1;
  for (int it = 0; it < 1000000; ++it) {
    if (!(t <= t_end)) return never;
    ++m_stats.ride_steps;
    const double tau = t - t0;
    const double hx = hx0 + wx * tau, hy = hy0 + wy * tau;
    const double u = zb_off + pl.z(t) - (za0 + va0 * tau - 0.5 * g * tau * tau);
    const double du = pl.v(t) - (va0 - g * tau);
    const double f = hx * hx + hy * hy + u * u - 1.0;
    const double df = 2.0 * (hx * wx + hy * wy + u * du);
    // Touching and approaching, or receding slower than half the floor speed that a contact with a
    // riding particle leaves at (do_pair_riding): contact now. (A slower recession is a sliding or
    // resting contact; searching on would take ulp-sized steps.)
    if (f <= 1e-12 && df <= ride_floor) return t;
    const double S = std::max(1e-3, std::min(0.05, t_end - t));  // step cap for the curvature bound
    const double U1 = std::fabs(du) + M * S, U0 = std::fabs(u) + U1 * S;
    const double K = 2.0 * ww + 2.0 * U1 * U1 + 2.0 * U0 * M;
    // First root of f + df s - K s^2 / 2 (f > 0, or touching and receding).
    double step = (df + std::sqrt(std::max(0.0, df * df + 2.0 * K * f))) / K;
    if (step > S) step = S;
    const double tn = t + step;
    if (!(tn > t)) return t;  // the step fell below one ulp of t: the contact is at t to round-off
    t = tn;
  }
  throw core::Error("md: the contact search of a free with a riding particle did not converge", false);
}

void Engine::do_pair_riding(int i, int j) {
  // The riding particle is part of the plate (infinite mass, velocity V z-hat): the free one is
  // reflected as off a moving wall, with the pair restitution law (and the TC rule on its own stamp);
  // the impulse goes to the plate (work J.V, dissipation (1 - e^2) u_n^2 / 2). If it then moves slower
  // than v_freeze relative to the plate, it rides too.
  const int fi = m_p[i].frozen ? j : i, ri = m_p[i].frozen ? i : j;
  Particle& a = m_p[fi];
  const double ta = a.t;
  bring_to_now(fi);
  const Particle& b = m_p[ri];
  const double V = m_cfg.plate.v(m_now);
  Vec3 r{b.x - a.x, b.y - a.y, ride_z(b, m_now) - a.z};
  r.x = min_image(r.x, m_lx);
  r.y = min_image(r.y, m_ly);
  const Vec3 n = (1.0 / norm(r)) * r;
  const Vec3 va{a.vx, a.vy, a.vz};
  const Vec3 u{va.x, va.y, va.z - V};  // relative to the plate
  const double un = dot(u, n);         // > 0: approaching (a moves towards b along n)
  // Normal relative velocity afterwards: -e un, but receding at least at the floor speed (the rest
  // rule of the plate, for contacts with riding particles: a sliding or resting contact, un <= 0 or
  // tiny, leaves at that speed instead of being found again at once).
  double un_after = un > 0 ? -restitution_pair(un, ta, -1e300) * un : un;
  if (un_after > -ride_rest_speed()) un_after = -ride_rest_speed(), ++m_stats.rests;
  const Vec3 vnew = va + (un_after - un) * n;
  const Vec3 unew{vnew.x, vnew.y, vnew.z - V};
  m_tally.pair_dissipated += 0.5 * (dot(u, u) - dot(unew, unew));
  m_tally.plate_work += (vnew.z - va.z) * V;
  m_tally.plate_impulse += vnew.z - va.z;
  ++m_stats.pair;
  ++m_count[fi];
  if (may_freeze(std::min(norm(u), norm(unew)))) {  // slow on arrival or on departure, as at the plate
    m_tally.pair_dissipated += 0.5 * dot(unew, unew);
    m_tally.plate_work += (V - vnew.z) * V;
    m_tally.plate_impulse += V - vnew.z;
    freeze(fi);
    return;
  }
  a.vx = vnew.x, a.vy = vnew.y, a.vz = vnew.z;
  compute_wall(fi);
}

// ---------------------------------------------------------------------------------------------------
// Queries and checks.

Vec3 Engine::position(std::size_t i, double t) const {
  const Particle& p = m_p[i];
  if (p.frozen) return {p.x, p.y, ride_z(p, t)};
  const double dt = t - p.t;
  return {(p.x + p.vx * dt) - static_cast<double>(p.img[0]) * m_lx,
          (p.y + p.vy * dt) - static_cast<double>(p.img[1]) * m_ly,
          (p.z + p.vz * dt - 0.5 * m_g * dt * dt) - static_cast<double>(p.img[2]) * m_lz};
}

Vec3 Engine::velocity(std::size_t i, double t) const {
  const Particle& p = m_p[i];
  if (p.frozen) return {0.0, 0.0, m_cfg.plate.v(t)};
  return {p.vx, p.vy, p.vz - m_g * (t - p.t)};
}

double Engine::kinetic_energy(double t) const {
  double e = 0;
  for (std::size_t k = 0; k < m_p.size(); ++k) {
    const Vec3 v = velocity(m_local[k], t);
    e += 0.5 * dot(v, v);
  }
  return e;
}

double Engine::potential_energy(double t) const {
  double e = 0;
  for (std::size_t k = 0; k < m_p.size(); ++k) e += m_g * position(m_local[k], t).z;
  return e;
}

Vec3 Engine::momentum(double t) const {
  Vec3 m;
  for (std::size_t k = 0; k < m_p.size(); ++k) m = m + velocity(m_local[k], t);
  return m;
}

template <class Position, class F>
void Engine::for_neighbours(int k, const Position& r, F&& f) const {
  int ix, iy, iz;
  m_grid.decode(m_cell[k], ix, iy, iz);
  const Vec3 rk = r(k);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = (ix + dx + m_grid.nx()) % m_grid.nx(), jy = (iy + dy + m_grid.ny()) % m_grid.ny();
        int jz = iz + dz;
        if (m_grid.periodic_z())
          jz = (jz + m_grid.nz()) % m_grid.nz();
        else if (jz < 0 || jz >= m_grid.nz())
          continue;
        for (int l = m_grid.head(m_grid.index(jx, jy, jz)); l >= 0; l = m_p[l].next) {
          if (l == k) continue;
          Vec3 d = r(l) - rk;
          d.x = min_image(d.x, m_lx);
          d.y = min_image(d.y, m_ly);
          if (m_grid.periodic_z()) d.z = min_image(d.z, m_lz);
          f(l, d);
        }
      }
}

void Engine::check_event(int i, int j) const {
  // Debug validation after a real event: the particles involved overlap nobody, are above the plate.
  const auto now = [&](int l) { return position(l, m_now); };
  auto check_one = [&](int k) {
    if (m_cfg.bottom == Bottom::plate) {
      const double gap = now(k).z - 0.5 - m_cfg.plate.z(m_now);
      if (gap < -1e-12)
        throw core::Error("md: particle " + std::to_string(m_id[k]) + " below the plate by " + std::to_string(-gap),
                          false);
    }
    for_neighbours(k, now, [&](int l, const Vec3& d) {
      if (norm(d) < 1.0 - 1e-10)
        throw core::Error("md: overlap of particles " + std::to_string(m_id[k]) + " and " + std::to_string(m_id[l]) +
                              " at t = " + std::to_string(m_now) + ": distance " + std::to_string(norm(d)),
                          false);
    });
  };
  check_one(i);
  if (j >= 0) check_one(j);
}

StateCheck Engine::check_state(double t, double tol) const {
  StateCheck s;
  const std::size_t n = m_p.size();
  std::vector<Vec3> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = position(i, t);
  const auto at = [&](int l) { return r[static_cast<std::size_t>(l)]; };
  const double cx = m_lx / m_grid.nx(), cy = m_ly / m_grid.ny(), cz = m_lz / m_grid.nz();
  for (std::size_t i = 0; i < n; ++i) {
    if (m_cfg.bottom == Bottom::plate) {
      const double gap = r[i].z - 0.5 - m_cfg.plate.z(t);
      s.min_plate_gap = std::min(s.min_plate_gap, gap);
      if (gap < -tol) ++s.below_plate;
    }
    int ix, iy, iz;
    m_grid.decode(m_cell[i], ix, iy, iz);
    if (r[i].x < ix * cx - tol || r[i].x > (ix + 1) * cx + tol || r[i].y < iy * cy - tol ||
        r[i].y > (iy + 1) * cy + tol || r[i].z < iz * cz - tol || r[i].z > (iz + 1) * cz + tol)
      ++s.wrong_cell;
    for_neighbours(static_cast<int>(i), at, [&](int l, const Vec3& d) {
      if (static_cast<std::size_t>(l) < i) return;  // each pair once
      const double dist = norm(d);
      s.min_distance = std::min(s.min_distance, dist);
      if (dist < 1.0 - tol) ++s.overlaps;
    });
  }
  return s;
}

std::size_t Engine::memory_bytes() const {
  return m_p.capacity() * sizeof(Particle) + m_event.capacity() * sizeof(Event) + m_wall.capacity() * sizeof(Wall) +
         (m_count.capacity() + m_cell.capacity() + m_prev.capacity() + m_local.capacity() + m_order.capacity()) *
             sizeof(std::int32_t) +
         m_id.capacity() * sizeof(std::uint64_t) + m_grid.memory_bytes() + m_queue.memory_bytes();
}

}  // namespace md
