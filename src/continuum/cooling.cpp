#include "continuum/cooling.hpp"

namespace continuum {

void cool_exactly(const Box& b, const ModelParams& m, const Closures& cl, double* u, double tau) {
  const std::size_t n = b.owned_cells();
  for (std::size_t c = 0; c < n; ++c) {
    double* U = u + ndof * c;
    U[4] += exact_cooling_delta(to_primitive(U, m), cl, tau);
  }
}

}  // namespace continuum
