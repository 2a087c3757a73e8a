#pragma once
// Constitutive relations of the Jenkins-Richman Navier-Stokes-order granular hydrodynamics for smooth
// inelastic hard spheres (physics.md §A.3, §A.4), in the "G form" with G = nu g0(nu), nu = (pi/6) n.
// Units sigma = m = g = 1: n in 1/sigma^3, T in m g sigma (energy per particle, (3/2) T = fluctuation
// kinetic energy), p in m g / sigma^2, mu and lambda in m sqrt(g sigma) / sigma^3 ... i.e. all in the
// project's units. Pure functions, no MPI, no PETSc: the RHS kernel calls Closures::evaluate() once per
// cell.
//
//   p      = n T [1 + 2(1+e) G]
//   mu     = (5 sqrt(pi)/96) n sqrt(T) [1/G + 16/5 + (64/25)(1 + 12/pi) G]        shear viscosity
//   lambda = (8/(3 sqrt(pi))) n G sqrt(T)                                          bulk viscosity
//   kappa  = (225 sqrt(pi)/1152) n sqrt(T) [1/G + 24/5 + (16/25)(9 + 32/pi) G]     conductivity
//   gamma  = (12/sqrt(pi)) (1 - e^2) n T^{3/2} G                                   collisional cooling
//   c^2    = T [Z + nu Z'(nu) + (2/3) Z^2],  Z = 1 + 2(1+e) G                     adiabatic sound speed
//
// mu, lambda and kappa are the elastic first-Sonine Enskog values (the Jenkins-Richman nearly-elastic
// approximation); the e-dependence is in p and gamma only. 1/G makes mu and kappa finite as n -> 0
// (n/G -> 6/(pi g0)), which is why the diffusivities mu/n, kappa/n blow up in the dilute region and the
// RHS caps them (see rhs_kernel.hpp).
//
// g0 is Torquato's (PRE 51, 3170 (1995)): Carnahan-Starling below the freezing fraction nu_f, then a
// pole at random close packing nu_c. Beyond nu_max < nu_c (option -cont_nu_max) g0 is continued along
// its tangent at nu_max (the treatment of the dense layer at impact): g0 stays finite (the step does not
// collapse as nu -> nu_c) but keeps rising steeply, so the pressure still resists compaction. Holding g0
// constant beyond nu_max instead lets the layer compact without bound (nu > 1 was seen at impact).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace continuum {

// The particle-particle restitution of the closures. constant: e = -restitution in p and gamma (the
// paper's continuum model). bizon_thermal: the MD's law e(v) = 1 - (1 - e0) v^{3/4} below v = sqrt(g
// sigma), e0 above (md/restitution.hpp), averaged at each cell's temperature over the Maxwellian
// collision kernel: the collisional pressure takes <(1 + e) v^2>/<v^2> for its (1 + e), the cooling
// <(1 - e^2) v^3>/<v^3> for its (1 - e^2), with the relative normal speed v distributed as
// exp(-v^2 / 4T) (docs/continuum.md "Restitution law"). An extension: it brings the laterally uniform
// layer close to MD's and gives the model an onset at f* = 0.25 (Gamma_c ~2.17), none at 0.4174.
enum class RestitutionLaw { constant, bizon_thermal };

// The two thermal averages of the Bizon law as functions of T, tabulated (closed forms in regularised
// incomplete gamma functions, evaluated once) on a uniform grid in u = (4T)^{1/8}, in which both are
// smooth (they go as u^3 as T -> 0), and interpolated linearly; held at their T = 100 values above
// (T is clipped at -cont_temperature_max, 50 by default).
class ThermalRestitution {
 public:
  explicit ThermalRestitution(double e0);
  static constexpr int intervals = 4096;
  static constexpr double T_top = 100.0;
  double e0() const { return m_e0; }
  // (1 + e) and (1 - e^2) averaged at temperature T; d(1 + e)/du (for T d(1 + e)/dT = u/8 d/du).
  void at(double T, double& one_plus_e, double& one_minus_e2, double& d_one_plus_e_du, double& u) const {
    // T <= 0 or NaN (an unlimited face reconstruction can give one) is taken as T = 0 (e = 1), so that
    // the index stays in the table.
    const double t4 = 4.0 * T > 0.0 ? 4.0 * T : 0.0;
    u = std::sqrt(std::sqrt(std::sqrt(t4)));
    const double s = std::min(u, m_u_top) * m_inv_du;
    const int i = std::min(int(s), intervals - 1);
    const double f = s - double(i);
    const double a0 = m_ope_p[i], a1 = m_ope_p[i + 1];
    one_plus_e = a0 + f * (a1 - a0);
    one_minus_e2 = m_ome2_p[i] + f * (m_ome2_p[i + 1] - m_ome2_p[i]);
    d_one_plus_e_du = u < m_u_top ? (a1 - a0) * m_inv_du : 0.0;
  }
  // The averages from their closed forms (the table's values; tests).
  static double mean_one_plus_e(double e0, double T);
  static double mean_one_minus_e2(double e0, double T);

 private:
  double m_e0, m_u_top, m_inv_du;
  std::vector<double> m_ope, m_ome2;
  const double *m_ope_p = nullptr, *m_ome2_p = nullptr;  // their data (plain loads in the vectorised loops)
};

// Regularised lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
double regularized_gamma_p(double a, double x);

struct ClosureParams {
  double restitution = 0.7;  // e, particle-particle normal restitution
  RestitutionLaw law = RestitutionLaw::constant;
  double nu_c = 0.64;         // random close packing (pole of g0)
  double nu_f = 0.49;         // freezing fraction (end of Carnahan-Starling)
  double nu_max = 0.63;       // g0 continues along its tangent beyond nu_max
  double nu_transport = 1.0;  // mu, lambda, kappa take G at min(nu, nu_transport) (>= nu_max: no effect)
  // mu, lambda and kappa (kinetic and collisional parts) times this factor: the sensitivity probe for
  // physics.md's [OPEN] question whether the transport coefficients carry (1+e)-dependent factors
  // (docs/continuum.md "Onset"). 1: the elastic Enskog values (multiplying by 1 changes no bit).
  double transport_scale = 1.0;
  // Contact pressure of the enduring contacts in the dense layer (-cont_contact_pressure; an extension,
  // off by default): p_c = P_c (nu - nu_s)^2 / (nu_c - nu)^5 above nu_s, the frictional-normal-stress
  // form of Johnson & Jackson (J. Fluid Mech. 176, 67 (1987)) with the exponents 2 and 5 it is commonly
  // used with (fixed: integer powers keep the loops vectorised), continued along its
  // tangent beyond nu_max like g0. It depends on nu only (a barotropic, elastic stress), so it is added
  // to the momentum equation with its work on the mean flow in the energy equation, not in the
  // temperature (rhs.hpp, add_contact_pressure): it carries the weight of a layer whose kinetic
  // pressure n T Z vanishes as T -> 0, where otherwise only nu can grow (docs/continuum.md "Contact
  // pressure"). P_c = 0: off (no bit changes).
  double contact_pressure = 0.0;  // P_c [m g / sigma^2]
  double contact_nu = 0.5;        // nu_s, where the contacts begin to carry load
  // Its sound speed also in the upwind fluxes' wave speed (-cont_contact_upwind; off by default: it
  // multiplies muscl_z's spurious current at rest, docs/continuum.md "Contact pressure"): the RHS kernels
  // take c = sqrt(c^2 + contact_c2(n)) for their faces.
  bool contact_upwind = false;
};

// Everything the RHS needs at one state (n, T), sharing sqrt(T), g0 and G.
struct Coefficients {
  double p = 0;       // pressure
  double mu = 0;      // shear viscosity
  double lambda = 0;  // bulk viscosity
  double kappa = 0;   // thermal conductivity
  double gamma = 0;   // collisional energy loss per unit volume and time
  double c2 = 0;      // adiabatic sound speed squared (evaluate_with_sound_speed only)
  // The kinetic (streaming, 1/G) parts of mu and kappa: the parts whose diffusivities mu/n, kappa/n
  // diverge as n -> 0 (the collisional parts vanish there and dominate the dense layer).
  double mu_kinetic = 0, kappa_kinetic = 0;
};

class Closures {
 public:
  static constexpr double pi = std::numbers::pi;
  static constexpr double sqrt_pi = 1.7724538509055160273;

  Closures() : Closures(ClosureParams{}) {}
  explicit Closures(const ClosureParams& p) : m_p(p) {
    const double nf = p.nu_f;
    m_g0_f = (1.0 - 0.5 * nf) / ((1.0 - nf) * (1.0 - nf) * (1.0 - nf));
    m_torquato = m_g0_f * (p.nu_c - p.nu_f);
    const double e = p.restitution;
    m_zfac = 2.0 * (1.0 + e);
    m_cool = 12.0 / sqrt_pi * (1.0 - e * e);
    m_g0_max = g0_torquato(p.nu_max);
    const double d = p.nu_c - p.nu_max;
    m_dg0_max =
        p.nu_max < p.nu_f ? (2.5 - p.nu_max) / std::pow(1.0 - p.nu_max, 4) : m_g0_f * (p.nu_c - p.nu_f) / (d * d);
    m_pc_max = contact_pole(p.nu_max, m_dpc_max);
    m_G_transport = G(p.nu_transport);
    m_iG_transport = 1.0 / m_G_transport;
    if (p.law == RestitutionLaw::bizon_thermal) {
      m_thermal_owner = std::make_shared<const ThermalRestitution>(e);
      m_thermal = m_thermal_owner.get();
    }
  }
  const ClosureParams& params() const { return m_p; }
  // The restitution law is temperature dependent (bizon_thermal). The functions without a Law template
  // argument follow the configured law (a branch per call); the *_as<Law> ones are fixed at compile time
  // for the vectorised loops, which pick the instance once per call (Law = true needs thermal()).
  // pressure_newton_step, eos and compressibility are the constant law's only (the hydrostatic faces,
  // which refuse the thermal law, and tests).
  bool thermal() const { return m_thermal != nullptr; }

  static double solid_fraction(double n) { return (pi / 6.0) * n; }
  static double number_density(double nu) { return (6.0 / pi) * nu; }

  // Torquato's radial distribution at contact; beyond nu_max continued along its tangent at nu_max.
  // Branch-free (selects, one division), so that the RHS loops vectorise: the selected branch is
  // computed with exactly the operations of the piecewise form, so the value is the same to the bit.
  // Lanes of the unselected branches may divide by zero; their results are discarded.
  double g0(double nu) const {
    const bool cs = nu < m_p.nu_f;  // Carnahan-Starling: (1 - nu/2) / (1 - nu)^3
    const double a = 1.0 - nu;
    const double num = cs ? 1.0 - 0.5 * nu : m_torquato;  // Torquato: g0_f (nu_c - nu_f) / (nu_c - nu)
    const double den = cs ? a * a * a : m_p.nu_c - nu;
    const double g = num / den;
    return nu > m_p.nu_max ? m_g0_max + m_dg0_max * (nu - m_p.nu_max) : g;
  }
  // d g0 / d nu (the tangent's slope beyond nu_max); branch-free like g0.
  double dg0(double nu) const {
    const bool cs = nu < m_p.nu_f;
    const double a = 1.0 - nu, d = m_p.nu_c - nu;
    const double num = cs ? 2.5 - nu : m_torquato;
    const double den = cs ? a * a * a * a : d * d;
    const double g = num / den;
    return nu > m_p.nu_max ? m_dg0_max : g;
  }
  double G(double nu) const { return nu * g0(nu); }
  // The contact pressure p_c(nu) and its slope d p_c / d nu (0 below nu_s and when P_c = 0). Branch-free
  // like g0 (the primitives loops stay vectorised).
  double contact_pressure(double nu) const {
    double dp;
    const double p = contact_pole(std::min(nu, m_p.nu_max), dp);
    return nu > m_p.nu_max ? m_pc_max + m_dpc_max * (nu - m_p.nu_max) : p;
  }
  double contact_slope(double nu) const {
    double dp;
    contact_pole(std::min(nu, m_p.nu_max), dp);
    return nu > m_p.nu_max ? m_dpc_max : dp;
  }
  bool contact() const { return m_p.contact_pressure > 0; }
  // The contact pressure's part of the sound speed squared, d p_c / d n = (pi/6) d p_c / d nu: in the
  // advective step limit (time_step.cpp), and in the upwind fluxes' wave speed only with
  // -cont_contact_upwind (there it multiplies the non-well-balanced muscl_z's spurious current in a layer
  // at rest, docs/continuum.md "Contact pressure"); the central contact force is stable under the SSP
  // schemes' step without it.
  double contact_c2(double n) const { return (pi / 6.0) * contact_slope(solid_fraction(n)); }
  // G of the transport coefficients: at min(nu, nu_transport) (the dense-transport sensitivity study;
  // off by default).
  double G_transport(double nu) const { return G(std::min(nu, m_p.nu_transport)); }

  template <bool Law>
  double pressure_as(double n, double T) const {
    return n * T * (1.0 + zfac<Law>(T) * G(solid_fraction(n)));
  }
  double pressure(double n, double T) const { return thermal() ? pressure_as<true>(n, T) : pressure_as<false>(n, T); }
  // One Newton step towards the density with pressure p at temperature T: n - (p(n) - p) / (dp/dn)_T,
  // (dp/dn)_T = T [Z + nu Z'(nu)], Z' = 2(1+e) (g0 + nu g0'); one g0 and one g0' (two divisions).
  double pressure_newton_step(double n, double T, double p) const {
    const double nu = solid_fraction(n);
    const double g = g0(nu), G = nu * g;
    const double f = n * T * (1.0 + m_zfac * G) - p;
    const double df = T * (1.0 + m_zfac * (G + nu * (g + nu * dg0(nu))));
    return n - f / df;
  }
  double shear_viscosity(double n, double T) const {
    const double g = G_transport(solid_fraction(n));
    return (5.0 * sqrt_pi / 96.0) * n * std::sqrt(T) * (1.0 / g + 16.0 / 5.0 + (64.0 / 25.0) * (1.0 + 12.0 / pi) * g) *
           m_p.transport_scale;
  }
  double bulk_viscosity(double n, double T) const {
    return (8.0 / (3.0 * sqrt_pi)) * n * G_transport(solid_fraction(n)) * std::sqrt(T) * m_p.transport_scale;
  }
  double conductivity(double n, double T) const {
    const double g = G_transport(solid_fraction(n));
    return (225.0 * sqrt_pi / 1152.0) * n * std::sqrt(T) *
           (1.0 / g + 24.0 / 5.0 + (16.0 / 25.0) * (9.0 + 32.0 / pi) * g) * m_p.transport_scale;
  }
  double cooling(double n, double T) const {
    const double cool = thermal() ? law_factors(T).cool : m_cool;
    return cool * n * T * std::sqrt(T) * G(solid_fraction(n));
  }

  // Compressibility factor Z = p/(nT) (constant law) and the adiabatic sound speed squared.
  double compressibility(double n) const { return 1.0 + m_zfac * G(solid_fraction(n)); }
  double sound_speed2(double n, double T) const { return evaluate_with_sound_speed(n, T).c2; }
  double sound_speed(double n, double T) const { return std::sqrt(sound_speed2(n, T)); }

  // Energy flux into a flat frictionless wall of restitution e_w from the gas next to it
  // (physics.md §A.6 candidate 2): D = (1 - e_w^2) n g0 T^{3/2} / sqrt(2 pi).
  double wall_dissipation(double n, double T, double e_wall) const {
    return (1.0 - e_wall * e_wall) * n * g0(solid_fraction(n)) * T * std::sqrt(T) / std::sqrt(2.0 * pi);
  }

  // Pressure and sound speed squared at once (one g0 evaluation): the face states of the upwind fluxes.
  void eos(double n, double T, double& p, double& c2) const {
    const double nu = solid_fraction(n);
    const double g = g0(nu);
    const double z = 1.0 + m_zfac * nu * g;
    p = n * T * z;
    c2 = T * (z + m_zfac * nu * (g + nu * dg0(nu)) + (2.0 / 3.0) * z * z);
  }

  // All coefficients and the sound speed at once (one g0 evaluation). With a temperature-dependent
  // Z = 1 + 2(1 + e(T)) G the adiabatic c^2 = (dp/dn)_T + (2/3) T [(dp/dT)_n / n]^2 takes
  // (dp/dT)_n / n = Z + 2 T (1 + e)'(T) G.
  Coefficients evaluate_with_sound_speed(double n, double T) const {
    return thermal() ? evaluate_with_sound_speed_as<true>(n, T) : evaluate_with_sound_speed_as<false>(n, T);
  }
  template <bool Law>
  Coefficients evaluate_with_sound_speed_as(double n, double T) const {
    const LawFactors f = Law ? law_factors(T) : LawFactors{m_zfac, m_cool, 0.0};
    Coefficients c = evaluate_impl(n, T, f.zf, f.cool);
    const double nu = solid_fraction(n);
    const double g0v = g0(nu), g = nu * g0v;
    const double z = 1.0 + f.zf * g, zt = Law ? z + f.T_dzf_dT * g : z;
    c.c2 = T * (z + f.zf * nu * (g0v + nu * dg0(nu)) + (2.0 / 3.0) * zt * zt);
    return c;
  }

  // All transport coefficients at once (the hot path of the RHS).
  Coefficients evaluate(double n, double T) const {
    return thermal() ? evaluate_as<true>(n, T) : evaluate_as<false>(n, T);
  }
  template <bool Law>
  Coefficients evaluate_as(double n, double T) const {
    if constexpr (Law) {
      const LawFactors f = law_factors(T);
      return evaluate_impl(n, T, f.zf, f.cool);
    } else {
      return evaluate_impl(n, T, m_zfac, m_cool);
    }
  }

 private:
  // The thermal law's factors at T: zf = 2 <1 + e>, cool = (12/sqrt(pi)) <1 - e^2>, and T d(zf)/dT.
  struct LawFactors {
    double zf, cool, T_dzf_dT;
  };
  LawFactors law_factors(double T) const {
    double ope, ome2, dope_du, u;
    m_thermal->at(T, ope, ome2, dope_du, u);
    return {2.0 * ope, (12.0 / sqrt_pi) * ome2, 2.0 * dope_du * u * 0.125};
  }
  template <bool Law>
  double zfac(double T) const {
    if constexpr (Law) {
      return law_factors(T).zf;
    } else {
      (void)T;
      return m_zfac;
    }
  }
  // The coefficients with the factors zf = 2 (1 + e) and cool = (12/sqrt(pi)) (1 - e^2) given.
  Coefficients evaluate_impl(double n, double T, double zf, double cool) const {
    const double nu = solid_fraction(n);
    const double g = G(nu);
    const double st = std::sqrt(T);
    const double nst = n * st;
    const double ig = 1.0 / g;
    const bool clip = nu > m_p.nu_transport;  // dense-transport study (off by default)
    const double gt = clip ? m_G_transport : g, igt = clip ? m_iG_transport : ig;
    Coefficients c;
    c.p = n * T * (1.0 + zf * g);
    c.mu_kinetic = (5.0 * sqrt_pi / 96.0) * nst * igt;
    c.kappa_kinetic = (225.0 * sqrt_pi / 1152.0) * nst * igt;
    c.mu = c.mu_kinetic + (5.0 * sqrt_pi / 96.0) * nst * (16.0 / 5.0 + (64.0 / 25.0) * (1.0 + 12.0 / pi) * gt);
    c.lambda = (8.0 / (3.0 * sqrt_pi)) * nst * gt;
    c.kappa =
        c.kappa_kinetic + (225.0 * sqrt_pi / 1152.0) * nst * (24.0 / 5.0 + (16.0 / 25.0) * (9.0 + 32.0 / pi) * gt);
    c.gamma = cool * nst * T * g;
    scale_transport(c);
    return c;
  }

  void scale_transport(Coefficients& c) const {
    const double s = m_p.transport_scale;
    c.mu *= s;
    c.lambda *= s;
    c.kappa *= s;
    c.mu_kinetic *= s;
    c.kappa_kinetic *= s;
  }
  // P_c x^2 / d^5 and its slope P_c (2 x / d^5 + 5 x^2 / d^6), x = max(nu - nu_s, 0), d = nu_c - nu
  // (nu <= nu_max < nu_c: d > 0); one division.
  double contact_pole(double nu, double& slope) const {
    const double x = std::max(nu - m_p.contact_nu, 0.0), d = m_p.nu_c - nu;
    const double d2 = d * d, id5 = 1.0 / (d2 * d2 * d), id = d2 * d2 * id5;
    const double p = m_p.contact_pressure * x * x * id5;
    slope = m_p.contact_pressure * x * id5 * (2.0 + 5.0 * x * id);
    return p;
  }
  double g0_torquato(double nu) const {
    if (nu < m_p.nu_f) {
      const double a = 1.0 - nu;
      return (1.0 - 0.5 * nu) / (a * a * a);
    }
    return m_g0_f * (m_p.nu_c - m_p.nu_f) / (m_p.nu_c - nu);
  }

  ClosureParams m_p;
  double m_g0_f = 0;      // g0 at nu_f (Carnahan-Starling), the Torquato prefactor
  double m_torquato = 0;  // g0_f (nu_c - nu_f): Torquato's numerator
  double m_g0_max = 0;    // g0 and its slope at nu_max (the tangent continuation)
  double m_dg0_max = 0;
  double m_pc_max = 0, m_dpc_max = 0;                         // p_c and its slope at nu_max
  double m_G_transport = 0, m_iG_transport = 0;               // G(nu_transport) and its inverse
  double m_zfac = 0;                                          // 2 (1 + e)
  double m_cool = 0;                                          // (12/sqrt(pi)) (1 - e^2)
  std::shared_ptr<const ThermalRestitution> m_thermal_owner;  // the thermal law's table (bizon_thermal)
  const ThermalRestitution* m_thermal = nullptr;
};

}  // namespace continuum
