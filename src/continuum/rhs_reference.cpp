// The original face-by-face RHS kernel (one face at a time, every branch inside the loop), kept as the
// readable reference of the fast kernel in rhs.cpp: tests require the two to agree bit for bit, and
// bench_continuum_rhs measures both in the same run (docs/benchmarks.md).
#include "continuum/rhs_reference.hpp"

#include <algorithm>
#include <cmath>

#include "continuum/kernels/flux.hpp"

namespace continuum {

namespace {
// Face coefficient: the arithmetic mean, but at most twice the smaller of the two (no division; equal
// to the mean wherever the two differ by less than a factor 3, so second order for smooth fields).
inline double bounded_mean(double a, double b) {
  return std::min(0.5 * (a + b), 2.0 * std::min(a, b));
}
}  // namespace

ReferenceRhsKernel::ReferenceRhsKernel(const ModelParams& model) : m_model(model), m_closures(model.closures) {}

void ReferenceRhsKernel::primitives(const Box& box, const double* u) {
  const std::size_t n = box.ghost_cells();
  for (auto* v : {&m_n, &m_ux, &m_uy, &m_uz, &m_T, &m_p, &m_E, &m_mu, &m_lam, &m_kap, &m_gam}) v->resize(n);
  const bool need_c = m_model.flux != FluxScheme::central;
  if (need_c) m_c.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double* U = u + ndof * c;
    const Primitive w = to_primitive(U, m_model);
    Coefficients k = need_c ? m_closures.evaluate_with_sound_speed(w.n, w.T) : m_closures.evaluate(w.n, w.T);
    cap_diffusivities(k, w.n, m_model);
    m_n[c] = w.n;
    m_ux[c] = w.ux;
    m_uy[c] = w.uy;
    m_uz[c] = w.uz;
    m_T[c] = w.T;
    m_p[c] = k.p;
    m_E[c] = U[4];
    m_mu[c] = k.mu;
    m_lam[c] = k.lambda;
    m_kap[c] = k.kappa;
    m_gam[c] = k.gamma;
    if (need_c) m_c[c] = std::sqrt(k.c2);
    // -cont_contact_upwind: the contact pressure's sound speed in the wave speed, c = sqrt(c^2 + d p_c / d n).
    if (need_c && m_closures.params().contact_upwind) m_c[c] = std::sqrt(m_c[c] * m_c[c] + m_closures.contact_c2(w.n));
  }
}

template <int D>
void ReferenceRhsKernel::face_fluxes(const Box& b, double g_eff) {
  constexpr int E1 = (D + 1) % 3, E2 = (D + 2) % 3;
  const std::ptrdiff_t sD = b.stride(D), s1 = b.stride(E1), s2 = b.stride(E2);
  const bool a1 = b.active(E1), a2 = b.active(E2);
  const double idD = 1.0 / m_model.spacing[D];
  const double q1 = 0.25 / m_model.spacing[E1];  // average of two central differences
  const double q2 = 0.25 / m_model.spacing[E2];
  const double* U[3] = {m_ux.data(), m_uy.data(), m_uz.data()};
  const bool walls = D == 2 && m_model.walls;
  const int nzg = b.global[2];
  const FluxScheme scheme =
      m_model.flux == FluxScheme::muscl_z ? (D == 2 ? FluxScheme::muscl : FluxScheme::central) : m_model.flux;
  const double eps4 = m_model.flux == FluxScheme::muscl_z && D != 2 ? m_model.lateral_dissipation : 0.0;
  const double k2 = m_model.flux == FluxScheme::muscl_z && D != 2 ? m_model.lateral_shock : 0.0;

  std::array<int, 3> fs = b.size;
  fs[D] += 1;
  auto& F = m_flux[D];
  F.resize(std::size_t(ndof) * fs[0] * fs[1] * fs[2]);
  std::size_t f = 0;
  for (int k = 0; k < fs[2]; ++k)
    for (int j = 0; j < fs[1]; ++j)
      for (int i = 0; i < fs[0]; ++i, f += ndof) {
        // Face between cell L (below along D) and cell R = the owned cell with offset (i, j, k).
        const int gi = b.start[0] + i, gj = b.start[1] + j, gk = b.start[2] + k;
        const std::ptrdiff_t R = static_cast<std::ptrdiff_t>(b.ghost_index(gi, gj, gk));
        const std::ptrdiff_t L = R - sD;
        const int wall = walls ? (gk == 0 ? -1 : (gk == nzg ? 1 : 0)) : 0;  // -1 plate, +1 ceiling

        // Face averages.
        const double uf[3] = {0.5 * (m_ux[L] + m_ux[R]), 0.5 * (m_uy[L] + m_uy[R]), 0.5 * (m_uz[L] + m_uz[R])};
        // Where a dense cell meets a near-vacuum one, the arithmetic mean would let the dense cell's
        // viscosity act on the vacuum cell's tiny mass (diffusivity mu_L/(2 n_R), far beyond the cap and
        // the step limit); bounded at twice the smaller coefficient, each cell sees at most twice its own
        // (capped) diffusivity.
        const double mu = bounded_mean(m_mu[L], m_mu[R]);
        const double lam = bounded_mean(m_lam[L], m_lam[R]);
        const double kap = bounded_mean(m_kap[L], m_kap[R]);

        // Velocity gradient at the face, g[e][a] = d u_a / d x_e.
        double g[3][3];
        for (int a = 0; a < 3; ++a) {
          const double* ua = U[a];
          g[D][a] = (ua[R] - ua[L]) * idD;
          g[E1][a] = a1 ? q1 * ((ua[L + s1] - ua[L - s1]) + (ua[R + s1] - ua[R - s1])) : 0.0;
          g[E2][a] = a2 ? q2 * ((ua[L + s2] - ua[L - s2]) + (ua[R + s2] - ua[R - s2])) : 0.0;
        }
        const double div = g[0][0] + g[1][1] + g[2][2];
        double tau[3];
        for (int a = 0; a < 3; ++a) tau[a] = mu * (g[D][a] + g[a][D]);
        tau[D] += (lam - (2.0 / 3.0) * mu) * div;

        double* Ff = F.data() + f;
        // Inviscid part.
        if (scheme == FluxScheme::central) {
          const double nf = 0.5 * (m_n[L] + m_n[R]);
          const double pf = 0.5 * (m_p[L] + m_p[R]);
          const double Ef = 0.5 * (m_E[L] + m_E[R]);
          const double mflux = nf * uf[D];
          Ff[0] = mflux;
          Ff[1] = mflux * uf[0];
          Ff[2] = mflux * uf[1];
          Ff[3] = mflux * uf[2];
          Ff[1 + D] += pf;
          Ff[4] = (Ef + pf) * uf[D];
          if (k2 > 0) {
            // Second-difference dissipation switched on by a density sensor (Jameson-Schmidt-Turkel),
            // with the fourth difference below reduced by it: at a steep lateral free surface (a
            // stripe's flank falling to the floor density) the central flux is not positive; there
            // e2 -> k2 (k2 = 1/2: the Rusanov flux) and the fourth difference is off; in the smooth
            // layer the sensor is ~(k dx)^2 times the pattern's relative amplitude.
            const std::ptrdiff_t LL = L - sD, RR = R + sD;
            const double s = std::max(std::fabs(uf[D]) + m_c[L], std::fabs(uf[D]) + m_c[R]);
            const double sl = std::fabs(m_n[R] - 2.0 * m_n[L] + m_n[LL]) / (m_n[R] + 2.0 * m_n[L] + m_n[LL]);
            const double sr = std::fabs(m_n[RR] - 2.0 * m_n[R] + m_n[L]) / (m_n[RR] + 2.0 * m_n[R] + m_n[L]);
            const double e2 = k2 * std::max(sl, sr);
            const double a = std::max(0.0, eps4 - e2) * s;
            const double b = e2 * s;
            auto d3 = [&](const std::vector<double>& w) { return w[RR] - 3.0 * w[R] + 3.0 * w[L] - w[LL]; };
            auto d3m = [&](const std::vector<double>& w) {
              return m_n[RR] * w[RR] - 3.0 * m_n[R] * w[R] + 3.0 * m_n[L] * w[L] - m_n[LL] * w[LL];
            };
            Ff[0] += a * d3(m_n) - b * (m_n[R] - m_n[L]);
            Ff[1] += a * d3m(m_ux) - b * (m_n[R] * m_ux[R] - m_n[L] * m_ux[L]);
            Ff[2] += a * d3m(m_uy) - b * (m_n[R] * m_uy[R] - m_n[L] * m_uy[L]);
            Ff[3] += a * d3m(m_uz) - b * (m_n[R] * m_uz[R] - m_n[L] * m_uz[L]);
            Ff[4] += a * d3(m_E) - b * (m_E[R] - m_E[L]);
          } else if (eps4 > 0) {
            // Fourth-difference dissipation (muscl_z's lateral faces): damps the odd-even modes the
            // central flux leaves alone, ~(k dx)^4 weaker at the pattern's wavelength.
            const std::ptrdiff_t LL = L - sD, RR = R + sD;
            const double a = eps4 * std::max(std::fabs(uf[D]) + m_c[L], std::fabs(uf[D]) + m_c[R]);
            auto d3 = [&](const std::vector<double>& w) { return w[RR] - 3.0 * w[R] + 3.0 * w[L] - w[LL]; };
            auto d3m = [&](const std::vector<double>& w) {
              return m_n[RR] * w[RR] - 3.0 * m_n[R] * w[R] + 3.0 * m_n[L] * w[L] - m_n[LL] * w[LL];
            };
            Ff[0] += a * d3(m_n);
            Ff[1] += a * d3m(m_ux);
            Ff[2] += a * d3m(m_uy);
            Ff[3] += a * d3m(m_uz);
            Ff[4] += a * d3(m_E);
          }
        } else {
          FaceState sl, sr;
          if (scheme == FluxScheme::rusanov) {
            sl = {m_n[L], {m_ux[L], m_uy[L], m_uz[L]}, m_T[L], m_p[L], m_E[L], m_c[L]};
            sr = {m_n[R], {m_ux[R], m_uy[R], m_uz[R]}, m_T[R], m_p[R], m_E[R], m_c[R]};
          } else {
            const std::ptrdiff_t LL = L - sD, RR = R + sD;
            const Limiter lim = m_model.limiter;
            auto recon = [&](const std::vector<double>& w, double& left, double& right) {
              const double dl = w[L] - w[LL], dc = w[R] - w[L], dr = w[RR] - w[R];
              left = w[L] + 0.5 * limited_slope(dl, dc, lim);
              right = w[R] - 0.5 * limited_slope(dc, dr, lim);
            };
            double nl, nr, xl, xr, yl, yr, zl, zr, tl, tr;
            recon(m_n, nl, nr);
            recon(m_ux, xl, xr);
            recon(m_uy, yl, yr);
            recon(m_uz, zl, zr);
            recon(m_T, tl, tr);
            // Wave speeds from the cells (local Lax-Friedrichs), pressures from the reconstructed states.
            if (m_closures.thermal()) {
              sl = face_state<true>(nl, xl, yl, zl, tl, m_closures, m_c[L]);
              sr = face_state<true>(nr, xr, yr, zr, tr, m_closures, m_c[R]);
            } else {
              sl = face_state<false>(nl, xl, yl, zl, tl, m_closures, m_c[L]);
              sr = face_state<false>(nr, xr, yr, zr, tr, m_closures, m_c[R]);
            }
            if (D == 2 && m_model.hydrostatic_reconstruction) {
              // Well-balanced z faces (flux.hpp): hydrostatic face pressures and the densities that have
              // them; at a wall the ghost side takes the inside's.
              const double gdz = g_eff * m_model.spacing[2];
              auto sl_fn = [lim](double a, double b) { return limited_slope(a, b, lim); };
              const double pl =
                  hydrostatic_face_pressure<1>(m_p[L], m_n[L], m_p[R], m_n[R], m_p[LL], m_n[LL], gdz, sl_fn);
              const double pr =
                  hydrostatic_face_pressure<-1>(m_p[R], m_n[R], m_p[L], m_n[L], m_p[RR], m_n[RR], gdz, sl_fn);
              sl = hydrostatic_state(sl, pl, m_p[L], m_n[L], gdz, m_closures);
              sr = hydrostatic_state(sr, pr, m_p[R], m_n[R], gdz, m_closures);
              mirror_density(sl, sr, wall < 0);
              mirror_density(sr, sl, wall > 0);
            }
          }
          rusanov_flux(sl, sr, D, Ff);
        }
        // Viscous stress and its work.
        Ff[1] -= tau[0];
        Ff[2] -= tau[1];
        Ff[3] -= tau[2];
        Ff[4] -= tau[0] * uf[0] + tau[1] * uf[1] + tau[2] * uf[2];
        // Heat flux q_D = -kappa dT/dx_D, or the inelastic wall's loss (out of the gas, into the wall).
        const WallBC* bc = wall < 0 ? &m_model.bottom : (wall > 0 && !m_lid ? &m_model.top : nullptr);
        if (bc && bc->thermal == ThermalBC::inelastic) {
          const std::ptrdiff_t in = wall < 0 ? R : L;
          const double loss = m_closures.wall_dissipation(m_n[in], m_T[in], bc->restitution);
          Ff[4] += wall < 0 ? -loss : loss;
        } else {
          Ff[4] -= kap * (m_T[R] - m_T[L]) * idD;
        }
      }
}

void ReferenceRhsKernel::evaluate(const Box& b, const double* u, double g_eff, double* rhs, bool lid) {
  m_lid = lid;
  primitives(b, u);
  if (b.active(0)) face_fluxes<0>(b, g_eff);
  if (b.active(1)) face_fluxes<1>(b, g_eff);
  if (b.active(2)) face_fluxes<2>(b, g_eff);
  const double id[3] = {1.0 / m_model.spacing[0], 1.0 / m_model.spacing[1], 1.0 / m_model.spacing[2]};
  const bool act[3] = {b.active(0), b.active(1), b.active(2)};
  // Face-array strides (in faces) for each direction's array.
  std::ptrdiff_t fst[3][3];
  for (int d = 0; d < 3; ++d) {
    std::array<int, 3> fs = b.size;
    fs[d] += 1;
    fst[d][0] = 1;
    fst[d][1] = fs[0];
    fst[d][2] = std::ptrdiff_t(fs[0]) * fs[1];
  }
  const bool cooling = m_model.cooling;
  const bool face_work = m_model.gravity_work == ModelParams::GravityWork::face && act[2];
  std::size_t o = 0;
  for (int k = 0; k < b.size[2]; ++k)
    for (int j = 0; j < b.size[1]; ++j)
      for (int i = 0; i < b.size[0]; ++i, ++o) {
        double r[ndof] = {0, 0, 0, 0, 0};
        for (int d = 0; d < 3; ++d) {
          if (!act[d]) continue;
          const std::ptrdiff_t f0 = i * fst[d][0] + j * fst[d][1] + k * fst[d][2];
          const double* Fm = m_flux[d].data() + ndof * f0;
          const double* Fp = m_flux[d].data() + ndof * (f0 + fst[d][d]);
          for (int c = 0; c < ndof; ++c) r[c] -= (Fp[c] - Fm[c]) * id[d];
        }
        const std::size_t gc = b.ghost_index(b.start[0] + i, b.start[1] + j, b.start[2] + k);
        const double* U = u + ndof * gc;
        r[3] -= U[0] * g_eff;
        if (face_work) {
          const std::ptrdiff_t f0 = i * fst[2][0] + j * fst[2][1] + k * fst[2][2];
          const double zm = m_flux[2][ndof * f0], zp = m_flux[2][ndof * (f0 + fst[2][2])];
          r[4] -= 0.5 * (zm + zp) * g_eff;
        } else {
          r[4] -= U[3] * g_eff;
        }
        if (cooling) r[4] -= m_gam[gc];
        double* out = rhs + ndof * o;
        for (int c = 0; c < ndof; ++c) out[c] = r[c];
      }
}

template void ReferenceRhsKernel::face_fluxes<0>(const Box&, double);
template void ReferenceRhsKernel::face_fluxes<1>(const Box&, double);
template void ReferenceRhsKernel::face_fluxes<2>(const Box&, double);

}  // namespace continuum
