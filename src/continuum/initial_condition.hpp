#pragma once
// The initial state (physics.md §A.7): a flat slab of solid fraction nu_0 = pour_fraction and depth
// H = areal_density (pi/6) / nu_0 on the plate, at rest at temperature T_0, above a uniform atmosphere
// at the density floor; the slab's density is lowered by the atmosphere's mass, so every column holds
// exactly areal_density particles per unit area (mass of the MD layer). Each column's slab density is
// multiplied by 1 + a (xi_ij - <xi>), xi uniform in [-1, 1) from Philox keyed by the global column
// index: a random lateral perturbation of relative amplitude a that keeps the total mass exact and is
// the same on any number of ranks. (The column's z_cm is unchanged by it; the pattern grows from the
// lateral pressure differences it creates.)
#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

#include "continuum/kernels/model.hpp"

namespace continuum {

struct LayerSpec {
  double areal_density = 6;  // particles per sigma^2
  double pour_fraction = 0.58;
  double temperature = 0.1;
  double noise = 0.01;  // relative amplitude of the column-density perturbation
  int mode = 0;         // 0: random per column (from seed); m >= 1: the cosine of m wavelengths across L_x
  std::uint64_t seed = 1;
  int nx = 1, ny = 1, nz = 160;
  double dz = 0.5;
};

class InitialLayer {
 public:
  InitialLayer(const LayerSpec& spec, const ModelParams& model);
  // Conserved values of global cell (i, j, k).
  void cell(int i, int j, int k, double* U) const;
  double slab_depth() const { return m_depth; }

 private:
  LayerSpec m_spec;
  ModelParams m_model;
  double m_depth = 0, m_slab_n = 0;
  std::vector<double> m_factor;  // per column
};

// The perturbation of a loaded state (-cont_initial_state_noise): every cell of column c (global column
// index i + nx j) has its conserved values (n, n u, E) multiplied by f_c = 1 + a (xi_c - xi_w), xi_c uniform
// in [-1, 1) from Philox (seed, Stream::continuum_state_noise) keyed by c, and xi_w the mass-weighted mean
// sum n xi_c / sum n over the whole grid, so that the total mass is kept (to rounding) and u and T of every
// cell are unchanged. `local` is this rank's range [first, first + size) of the state in natural order
// (nz x ny x nx x ndof); the weighted mean is an exact sum (core::ExactSum), so the result is the same bits
// on any rank count. Collective over comm. Requires 0 <= a < 0.5 (f_c > 0).
void perturb_columns(MPI_Comm comm, std::span<double> local, std::uint64_t first, std::uint64_t columns,
                     double amplitude, std::uint64_t seed);

}  // namespace continuum
