#pragma once
// The physical scene shared by all three models: the box, the layer, the drive and the sampling.
//
// Declared once in scene_table(); every derived quantity (depth H, frequency, amplitude A, period, N)
// is computed in Scene::from_config() and nowhere else. Units: sigma = m = g = 1.
//
// Plate drive (physics.md §1): z_p(t) = A [1 + sin(omega t)], between 0 and 2A; t = 0 (mod period) is
// the plate at mid position moving up, the phase at which patterns are sampled.
#include <cstdint>

#include "core/parameters.hpp"

namespace core {

const ParamTable& scene_table();

struct Scene {
  // Declared parameters.
  double lx = 42, ly = 42;     // box [sigma]
  double areal_density = 6;    // particles per sigma^2 of plate
  double pour_fraction = 0.0;  // solid fraction of the layer as poured
  double fstar = 0.4174;       // f* = f sqrt(H/g)
  double gamma = 2.2;          // A omega^2 / g
  double restitution = 0.7;    // e (pairs; MD: value above sqrt(g sigma) of the velocity law)
  double ceiling = 200;        // MD ceiling height above z = 0 [sigma]
  long long transient_cycles = 400;
  long long average_cycles = 100;
  double sample_phase = 0;  // fraction of a cycle at which patterns are sampled
  double bin_size = 1;      // pattern bin edge [sigma]
  std::uint64_t seed = 1;

  // Derived values (from_config).
  double depth = 0;            // H = areal_density * (pi/6) / pour_fraction [sigma]
  double frequency = 0;        // f = f*/sqrt(H/g) [sqrt(g/sigma)]
  double omega = 0;            // 2 pi f
  double period = 0;           // 1/f [sqrt(sigma/g)]
  double amplitude = 0;        // A = Gamma g / omega^2 [sigma]
  long long particles = 0;     // N = areal_density lx ly (must be an integer)
  int bins_x = 0, bins_y = 0;  // lx / bin_size, ly / bin_size (must divide exactly)

  static Scene from_config(const Config& cfg);  // validates the combinations; throws core::Error

  // Plate kinematics at time t (lab frame).
  double plate_z(double t) const;
  double plate_v(double t) const;
  double plate_a(double t) const;
  double total_cycles() const { return static_cast<double>(transient_cycles + average_cycles); }
};

}  // namespace core
