#pragma once
// A continuum state from grains (-cont_initial_md: the MD's state as the continuum's initial condition,
// docs/continuum.md "From the MD's state").
//
// The grains are given in the plate frame (z measured from the plate, velocities relative to it). Each
// grain's mass, momentum and kinetic energy are spread over the cells its sphere (diameter sigma)
// overlaps, with the weight f(x) f(y) f(z), f the fraction of the sphere's volume between a cell's two
// faces along that axis (exact along each axis, so the totals are exact; the product of the three stands
// for the sphere's volume in the cell). Then each column's sums are smoothed along z by a binomial filter
// (passes of (1, 2, 1)/4, reflected at the walls: every total is kept) of standard deviation `smoothing`:
// a packing's layers (the planes through its grains' centres reach a solid fraction of 0.9) are structure
// below the continuum's scale and would put cells past close packing. A cell's u is its momentum over its
// mass and its T the velocity variance of the grains weighted alike, >= 0 (a convex combination), raised
// to the temperature floor where below it (a cell reached by one grain only). With min_density > 0, after
// the filter each column's layer ends below its first cell (from the plate up) holding less than
// min_density grains per unit volume, and all the sums above it (the fringe, lone grains above the layer)
// go into the layer's top cell (light cells at the plate into its first cell). Mass, momentum and the
// energy are the grains' (plate frame) to rounding, plus the floor's atmosphere at rest.
#include <cstdint>
#include <span>
#include <vector>

namespace continuum {

struct Grain {
  double x = 0, y = 0, z = 0;     // z: the centre's height above the plate [sigma]
  double vx = 0, vy = 0, vz = 0;  // relative to the plate
};

struct GrainGrid {
  int nx = 1, ny = 1, nz = 1;
  double dx = 1, dy = 1, dz = 1;  // lx = nx dx, ly = ny dy (periodic), height = nz dz
  double smoothing = 0.35;        // standard deviation of the vertical filter [sigma]; 0: none
  double min_density = 0;         // detached mass: see grain_state(); 0: none [grains per sigma^3]
  double density_floor = 1e-9;    // added to every cell (the near vacuum)
  double temperature_floor = 1e-6;
};

// The number of (1, 2, 1)/4 passes whose standard deviation sqrt(passes / 2) dz is nearest `smoothing`.
int smoothing_passes(double smoothing, double dz);

// Conserved values (n, n u, E; ndof per cell) of cells [first, first + count) of the natural order (x
// fastest, then y, then z); every call deposits all grains on every column (the planes they and the filter
// reach), so any split of the range gives the same values. Grains must lie inside the box: 0.5 <= z <=
// height - 0.5 to 1e-9 sigma (else core::Error); x and y are wrapped into the periodic box.
std::vector<double> grain_state(std::span<const Grain> grains, const GrainGrid& grid, std::uint64_t first,
                                std::uint64_t count);

// The fraction of a sphere of diameter 1 centred at height zc that lies between the planes a < b.
double sphere_slab_fraction(double zc, double a, double b);

}  // namespace continuum
