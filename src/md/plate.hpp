#pragma once
// The bottom plate: kinematics and the earliest contact of a free particle with it.
//
// Sinusoidal plate z_p(t) = A [1 + sin(omega t)] (between 0 and 2A; t = 0 mod T is the plate at mid
// height moving up, physics.md §1), or a fixed plate at height z_p = base. The phase is evaluated from
// the cycle count and the time within the cycle (omega (t - k T), k = floor(t / T)), so sin() is
// always called with an argument in [0, 2 pi) (validation.md A10.4).
//
// first_contact(): a free particle moves on z(t) = z0 + vz tau - g tau^2 / 2 (tau = t - t0). It touches
// the plate when h(t) = z(t) - r - z_p(t) = 0 with h decreasing (approach), r = sigma/2. Since
// h''(t) = -g (1 - Gamma sin(omega t)), h is concave where Gamma sin(omega t) < 1 and convex where it is
// larger: the time axis splits at the phases asin(1/Gamma) and pi - asin(1/Gamma) into pieces of fixed
// curvature (physics.md §B.2, as in the 1998 code). On each piece h' is monotone, so h has at most one
// extremum there; splitting at it leaves monotone sub-pieces, and a monotone sub-piece holds a root iff
// h changes sign across it. The pieces are visited in time order, so the root returned is the first
// one: none is missed. The root is refined inside its bracket to a few ulp and the left end of the
// bracket (h >= 0) is returned, so the contact is never late and the particle is never below the plate
// at the event. The search ends at the latest possible contact, when z(t) = r (the plate's lowest
// point is z = 0). Pure function of (z0, vz, t0): the same state always gives the same time.
#include <limits>

namespace md {

enum class PlateMotion { sinusoidal, fixed };

class Plate {
 public:
  Plate() = default;
  // amplitude A [sigma] and omega [sqrt(g/sigma)] for the sinusoidal plate; base [sigma] for the fixed one.
  Plate(PlateMotion motion, double amplitude, double omega, double base = 0.0);

  PlateMotion motion() const { return m_motion; }
  double amplitude() const { return m_amp; }
  double omega() const { return m_omega; }
  double period() const { return m_period; }

  double z(double t) const;
  double v(double t) const;
  double a(double t) const;
  // omega (t - k T) in [0, 2 pi), k = floor(t / T) (sinusoidal plate).
  double phase(double t) const;
  // The first time later than `after` at which the phase is theta (in [0, 2 pi)).
  double next_at_phase(double theta, double after) const;

  // Earliest t >= t0 with z(t) - r = z_p(t) approached from above, for a particle at height z0 with
  // vertical velocity vz at t0 under gravity g > 0 (see the header comment). Returns t0 if the particle
  // is at or below the contact height and approaching at t0.
  double first_contact(double z0, double vz, double t0, double g, double r = 0.5) const;

 private:
  double contact_fixed(double z0, double vz, double t0, double g, double r) const;
  double contact_sinusoidal(double z0, double vz, double t0, double g, double r) const;

  PlateMotion m_motion = PlateMotion::fixed;
  double m_amp = 0, m_omega = 1, m_period = 0, m_base = 0;
};

inline constexpr double never = std::numeric_limits<double>::infinity();

}  // namespace md
