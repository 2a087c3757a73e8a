#include "core/scene.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"

namespace core {

const ParamTable& scene_table() {
  static const ParamTable t = [] {
    ParamTable s("shaker scene (box, layer, drive, sampling; units sigma = m = g = 1)", "");
    s.real("lx", 42, "sigma", "box length along x (periodic)", Range::left_open(0, 1e5))
        .real("ly", 42, "sigma", "box length along y (periodic)", Range::left_open(0, 1e5))
        .real("areal_density", 6, "1/sigma^2", "particles per unit plate area (N = areal_density lx ly)",
              Range::left_open(0, 50))
        .real("pour_fraction", pi / 5.4, "1",
              "solid fraction of the layer as poured; H = areal_density (pi/6)/pour_fraction (default gives "
              "the paper's H = 5.4 sigma at 6/sigma^2)",
              Range::left_open(0, 0.7405))
        .real("fstar", 0.4174, "1", "dimensionless drive frequency f* = f sqrt(H/g)", Range::left_open(0, 10))
        .real("gamma", 2.2, "1", "dimensionless plate acceleration Gamma = A omega^2/g", Range::closed(0, 50))
        .real("restitution", 0.7, "1",
              "normal restitution e (MD: its value for v_n >= sqrt(g sigma); continuum: the constant e)",
              Range::left_open(0, 1))
        .real("ceiling", 200, "sigma", "MD ceiling height (fixed, lab frame, above z = 0)", Range::left_open(0, 1e5))
        .integer("transient_cycles", 400, "cycles", "plate cycles before averaging starts", Range::closed(0, 1e9))
        .restartable()
        .integer("average_cycles", 100, "cycles", "plate cycles averaged after the transient", Range::closed(0, 1e9))
        .restartable()
        .real("sample_phase", 0, "cycles",
              "phase of the cycle at which patterns are sampled (0: plate at mid height moving up)",
              Range::right_open(0, 1))
        .real("bin_size", 1, "sigma", "edge of the square pattern bins (must divide lx and ly)",
              Range::left_open(0, 1e4))
        .integer("seed", 1, "1", "seed of every random stream of the run (Philox key)", Range::closed(0, 9.0e15));
    return s;
  }();
  return t;
}

static int exact_division(double l, double b, const char* what) {
  const double q = l / b;
  const double r = std::round(q);
  if (r < 1 || std::fabs(q - r) > 1e-9 * q)
    throw Error(std::string("option -bin_size = ") + std::to_string(b) + " does not divide -" + what + " = " +
                std::to_string(l) + " into whole bins");
  return static_cast<int>(r);
}

Scene Scene::from_config(const Config& cfg) {
  Scene s;
  s.lx = cfg.real("lx");
  s.ly = cfg.real("ly");
  s.areal_density = cfg.real("areal_density");
  s.pour_fraction = cfg.real("pour_fraction");
  s.fstar = cfg.real("fstar");
  s.gamma = cfg.real("gamma");
  s.restitution = cfg.real("restitution");
  s.ceiling = cfg.real("ceiling");
  s.transient_cycles = cfg.integer("transient_cycles");
  s.average_cycles = cfg.integer("average_cycles");
  s.sample_phase = cfg.real("sample_phase");
  s.bin_size = cfg.real("bin_size");
  s.seed = static_cast<std::uint64_t>(cfg.integer("seed"));

  s.depth = s.areal_density * (pi / 6.0) / s.pour_fraction;
  s.frequency = s.fstar / std::sqrt(s.depth / gravity);
  s.omega = 2 * pi * s.frequency;
  s.period = 1.0 / s.frequency;
  s.amplitude = s.gamma * gravity / (s.omega * s.omega);
  const double n = s.areal_density * s.lx * s.ly;
  s.particles = static_cast<long long>(std::llround(n));
  if (std::fabs(n - static_cast<double>(s.particles)) > 1e-6)
    throw Error("options -areal_density * -lx * -ly = " + std::to_string(n) + " is not a whole number of particles");
  s.bins_x = exact_division(s.lx, s.bin_size, "lx");
  s.bins_y = exact_division(s.ly, s.bin_size, "ly");
  return s;
}

double Scene::plate_z(double t) const {
  return amplitude * (1.0 + std::sin(omega * t));
}
double Scene::plate_v(double t) const {
  return amplitude * omega * std::cos(omega * t);
}
double Scene::plate_a(double t) const {
  return -amplitude * omega * omega * std::sin(omega * t);
}

}  // namespace core
