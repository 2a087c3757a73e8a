#include "continuum/initial_condition.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/exact_reduce.hpp"
#include "core/rng.hpp"
#include "core/units.hpp"

namespace continuum {

InitialLayer::InitialLayer(const LayerSpec& spec, const ModelParams& model) : m_spec(spec), m_model(model) {
  m_depth = spec.areal_density * (core::pi / 6.0) / spec.pour_fraction;
  const double height = spec.nz * spec.dz;
  m_slab_n = (spec.areal_density - model.density_floor * height) / m_depth;
  const std::size_t columns = std::size_t(spec.nx) * spec.ny;
  m_factor.assign(columns, 1.0);
  if (spec.mode > 0 && spec.noise > 0) {
    // One lateral Fourier mode: its column sum vanishes for 0 < m < nx, so the mass is the slab's.
    for (int j = 0; j < spec.ny; ++j)
      for (int i = 0; i < spec.nx; ++i)
        m_factor[std::size_t(i) + std::size_t(spec.nx) * j] =
            1.0 + spec.noise * std::cos(2.0 * core::pi * spec.mode * (i + 0.5) / spec.nx);
  } else if (columns > 1 && spec.noise > 0) {
    const core::Philox rng(spec.seed, core::Stream::continuum_initial);
    std::vector<double> xi(columns);
    double mean = 0;
    for (std::size_t c = 0; c < columns; ++c) {
      xi[c] = 2.0 * rng.uniforms(c, 0)[0] - 1.0;
      mean += xi[c];
    }
    mean /= double(columns);
    for (std::size_t c = 0; c < columns; ++c) m_factor[c] = 1.0 + spec.noise * (xi[c] - mean);
  }
}

void InitialLayer::cell(int i, int j, int k, double* U) const {
  const double lo = k * m_spec.dz;
  const double filled = std::clamp((m_depth - lo) / m_spec.dz, 0.0, 1.0);  // fraction of the cell in the slab
  const double f = m_factor[std::size_t(i) + std::size_t(m_spec.nx) * j];
  Primitive w;
  w.n = m_model.density_floor + filled * m_slab_n * f;
  w.T = m_spec.temperature;
  to_conserved(w, U);
}

void perturb_columns(MPI_Comm comm, std::span<double> local, std::uint64_t first, std::uint64_t columns,
                     double amplitude, std::uint64_t seed) {
  if (!(amplitude >= 0 && amplitude < 0.5)) throw core::Error("perturb_columns: amplitude outside [0, 0.5)");
  if (first % ndof != 0 || local.size() % ndof != 0)
    throw core::Error("perturb_columns: the range does not hold whole cells");
  const core::Philox rng(seed, core::Stream::continuum_state_noise);
  auto xi = [&](std::uint64_t cell) { return 2.0 * rng.uniforms(cell % columns, 0)[0] - 1.0; };
  const std::uint64_t cell0 = first / ndof, cells = local.size() / ndof;
  core::ExactSum sums[2];  // sum n, sum n xi
  for (std::uint64_t c = 0; c < cells; ++c) {
    const double n = local[ndof * c];
    sums[0].add(n);
    sums[1].add(n * xi(cell0 + c));
  }
  const std::vector<double> total = core::exact_allreduce(comm, sums);
  const double mean = total[0] > 0 ? total[1] / total[0] : 0.0;
  for (std::uint64_t c = 0; c < cells; ++c) {
    const double f = 1.0 + amplitude * (xi(cell0 + c) - mean);
    for (int d = 0; d < ndof; ++d) local[ndof * c + d] *= f;
  }
}

}  // namespace continuum
