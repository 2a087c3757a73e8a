// F = 0: linear growth rates, mean-field stripes against an independent Galerkin/Newton solve, and the
// Lyapunov functional, the approach to saturation (validation.md §C1, §C2, §C3, §C5).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "sh/solver.hpp"
#include "sh_test_util.hpp"
#include "support/mpi_test.hpp"

using sh::Complex;
using sh::Scheme;

namespace {

// x with m x = b (m: n x n row-major, n = b.size()), Gaussian elimination with partial pivoting.
std::vector<double> solve_dense(std::vector<double> m, std::vector<double> b) {
  const int n = int(b.size());
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int h = c + 1; h < n; ++h)
      if (std::fabs(m[h * n + c]) > std::fabs(m[piv * n + c])) piv = h;
    for (int k = 0; k < n; ++k) std::swap(m[c * n + k], m[piv * n + k]);
    std::swap(b[c], b[piv]);
    for (int h = c + 1; h < n; ++h) {
      const double f = m[h * n + c] / m[c * n + c];
      for (int k = c; k < n; ++k) m[h * n + k] -= f * m[c * n + k];
      b[h] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; --c) {
    for (int k = c + 1; k < n; ++k) b[c] -= m[c * n + k] * b[k];
    b[c] /= m[c * n + c];
  }
  return b;
}

// Steady stripes psi = sum_{n odd} a_n cos(n k x) of the 1-D SH equation (F = 0), by Newton's method
// on the Galerkin equations (eps - (1 - n^2 k^2)^2) a_n = [psi^3]_n with `harmonics` odd modes.
// [f]_n is the cosine coefficient, computed by quadrature on M points (exact for these polynomials).
std::vector<double> galerkin_stripes(double eps, int harmonics, double k = 1.0) {
  const int M = 96;
  std::vector<double> a(harmonics, 0.0);
  a[0] = std::sqrt(4 * eps / 3);
  auto coef = [&](const std::vector<double>& f, int n) {
    double s = 0;
    for (int p = 0; p < M; ++p) s += f[p] * std::cos(n * 2 * core::pi * p / M);
    return 2 * s / M;
  };
  for (int it = 0; it < 50; ++it) {
    std::vector<double> psi(M, 0.0), psi2(M);
    for (int p = 0; p < M; ++p) {
      for (int h = 0; h < harmonics; ++h) psi[p] += a[h] * std::cos((2 * h + 1) * 2 * core::pi * p / M);
      psi2[p] = psi[p] * psi[p];
    }
    std::vector<double> cube(M);
    for (int p = 0; p < M; ++p) cube[p] = psi[p] * psi2[p];
    std::vector<double> r(harmonics), jac(harmonics * harmonics);
    for (int h = 0; h < harmonics; ++h) {
      const int n = 2 * h + 1;
      const double lin = eps - (1.0 - n * n * k * k) * (1.0 - n * n * k * k);
      r[h] = lin * a[h] - coef(cube, n);
      for (int c = 0; c < harmonics; ++c) {
        std::vector<double> d(M);
        for (int p = 0; p < M; ++p) d[p] = 3 * psi2[p] * std::cos((2 * c + 1) * 2 * core::pi * p / M);
        jac[h * harmonics + c] = (h == c ? lin : 0.0) - coef(d, n);
      }
    }
    std::vector<double> b(harmonics);
    for (int h = 0; h < harmonics; ++h) b[h] = -r[h];
    b = solve_dense(jac, b);  // jac * da = -r
    double step = 0;
    for (int h = 0; h < harmonics; ++h) {
      a[h] += b[h];
      step = std::max(step, std::fabs(b[h]));
    }
    if (step < 1e-15) break;
  }
  return a;
}

std::vector<Complex> gather_spectrum(const sh::Solver& s) {
  const auto& f = s.fft();
  std::vector<double> mine;
  for (int ml = 0; ml < f.cols(); ++ml)
    for (int n = 0; n < f.ny(); ++n) {
      mine.push_back(s.spectrum()[ml * f.spec_stride() + n].real());
      mine.push_back(s.spectrum()[ml * f.spec_stride() + n].imag());
    }
  const int size = testsupport::size(f.comm());
  std::vector<int> counts(size), displs(size);
  int c = int(mine.size());
  MPI_Allgather(&c, 1, MPI_INT, counts.data(), 1, MPI_INT, f.comm());
  int tot = 0;
  for (int r = 0; r < size; ++r) displs[r] = tot, tot += counts[r];
  std::vector<double> all(tot);
  MPI_Allgatherv(mine.data(), c, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, f.comm());
  std::vector<Complex> out(all.size() / 2);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = Complex(all[2 * k], all[2 * k + 1]);
  return out;
}

}  // namespace

TEST(ShDeterministic, ExactSchemesGrowEachModeAtItsLinearRate) {
  // Non-square box and grid: a swapped axis or a wrong 2 pi/L would change the rates.
  const sh::Grid g = shtest::grid(24, 16, 4 * core::pi, 3 * core::pi);
  for (Scheme scheme : {Scheme::etd1, Scheme::etd2}) {
    const double dt = 0.1, eps = 0.05;
    sh::Solver s(MPI_COMM_WORLD, shtest::settings(g, eps, 0.0, dt, scheme));
    s.set_random(1e-8);  // psi^3 ~ 1e-24: the cubic changes the modes kept below by < 1e-13 relative
    const auto before = gather_spectrum(s);
    s.step();
    const auto one = gather_spectrum(s);
    const int steps = 10;
    s.run(steps - 1);
    const auto after = gather_spectrum(s);
    const double t = steps * dt;
    double worst_rate = 0, worst_factor = 0;
    int checked = 0;
    for (int m = 0; m < g.nxh(); ++m)
      for (int n = 0; n < g.ny; ++n) {
        const double rate = sh::growth_rate(eps, g.k2(m, n));
        const Complex a0 = before[m * g.ny + n], a1 = one[m * g.ny + n], a10 = after[m * g.ny + n];
        // Modes that decay by more than e^-10 over the run are left out: there the cubic's O(1e-24)
        // contribution is no longer negligible against the mode itself.
        if (std::abs(a0) < 1e-12 || std::fabs(rate) * t > 10 || std::fabs(rate) < 1e-6) continue;
        // validation.md C1: the one-step factor is e^{L dt} to 1e-12.
        worst_factor =
            std::max(worst_factor, std::abs(a1 - std::exp(rate * dt) * a0) / std::abs(std::exp(rate * dt) * a0));
        // The issue: the rate extracted over 10 steps, ln|a10/a0|/t, is eps - (1 - k^2)^2 to 1e-8 relative.
        worst_rate =
            std::max(worst_rate, std::fabs(std::log(std::abs(a10) / std::abs(a0)) / t - rate) / std::fabs(rate));
        ++checked;
      }
    EXPECT_GT(checked, 20);
    EXPECT_LT(worst_rate, 1e-8) << sh::scheme_name(scheme);
    EXPECT_LT(worst_factor, 1e-12) << sh::scheme_name(scheme);
  }
}

TEST(ShDeterministic, SemiImplicitAmplificationFactorAndFirstOrderRate) {
  const sh::Grid g = shtest::grid(24, 16, 4 * core::pi, 3 * core::pi);
  const double eps = 0.05;
  double err_prev = 0;
  for (double dt : {1e-2, 1e-3}) {
    sh::Solver s(MPI_COMM_WORLD, shtest::settings(g, eps, 0.0, dt, Scheme::semi_implicit));
    s.set_random(1e-8);
    const auto before = gather_spectrum(s);
    s.step();
    const auto after = gather_spectrum(s);
    double worst_factor = 0, worst_rate = 0;
    for (int m = 0; m < g.nxh(); ++m)
      for (int n = 0; n < g.ny; ++n) {
        const double rate = sh::growth_rate(eps, g.k2(m, n));
        const Complex a0 = before[m * g.ny + n], a1 = after[m * g.ny + n];
        if (std::abs(a0) < 1e-12) continue;
        const double factor = 1.0 / (1.0 - dt * rate);
        worst_factor = std::max(worst_factor, std::abs(a1 - factor * a0) / std::abs(factor * a0));
        // Near k = 1 (|L| <= 0.1) the extracted rate has the first-order error dt L^2/2.
        if (std::fabs(rate) < 0.1 && std::fabs(rate) > 1e-6)
          worst_rate = std::max(worst_rate, std::fabs(std::log(std::abs(a1 / a0)) / dt - rate));
      }
    EXPECT_LT(worst_factor, 1e-12);
    if (err_prev > 0) {
      EXPECT_NEAR(err_prev / worst_rate, 10.0, 0.5);  // first order in dt
    }
    err_prev = worst_rate;
  }
}

TEST(ShDeterministic, StripesSaturateAtTheGalerkinAmplitude) {
  // eps = 0.1, F = 0, box of exactly two wavelengths; a small single-mode seed along x grows to the
  // mean-field stripes. The reference is an independent Galerkin/Newton solve with 6 odd harmonics
  // (it reproduces validation.md C2: <psi^2> = 0.06670135 at eps = 0.1). Every scheme has exact fixed
  // points, so the saturated value must not depend on dt; 1e-4 relative is the tolerance, the
  // solver reaches ~1e-12 (the residual approach e^{-2 eps t} after 400 time units).
  const double eps = 0.1;
  const auto a = galerkin_stripes(eps, 6);
  double ref = 0;
  for (double v : a) ref += 0.5 * v * v;
  if (testsupport::rank() == 0)
    std::printf("Galerkin <psi^2>(eps = 0.1) = %.10f, a1 = %.10f, a3 = %.4e\n", ref, a[0], a[1]);
  for (Scheme scheme : {Scheme::etd1, Scheme::etd2, Scheme::semi_implicit})
    for (double dt : {0.5, 0.2}) {
      sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::two_wavelengths(), eps, 0.0, dt, scheme));
      s.set_stripes(1e-2, 2);
      s.run(std::int64_t(400 / dt));
      const double p2 = shtest::psi2_parseval(s);
      const auto field = s.gather_field(0);
      if (testsupport::rank() == 0) {
        EXPECT_NEAR(p2 / ref - 1, 0.0, 1e-9) << sh::scheme_name(scheme) << " dt " << dt;
        EXPECT_NEAR(shtest::psi2_field(field) / ref - 1, 0.0, 1e-9) << sh::scheme_name(scheme) << " dt " << dt;
        // The first and third harmonics themselves: psi(x) = a1 cos x + a3 cos 3x + ... along j = 0.
        double c1 = 0, c3 = 0;
        for (int i = 0; i < 42; ++i) {
          const double x = i * (4 * core::pi / 42);
          c1 += field[i] * std::cos(x) * 2 / 42;
          c3 += field[i] * std::cos(3 * x) * 2 / 42;
        }
        EXPECT_NEAR(c1, a[0], 1e-9 * a[0]);
        EXPECT_NEAR(c3, a[1], 1e-6 * std::fabs(a[1]));
      }
    }
}

TEST(ShDeterministic, LyapunovFunctionalNeverIncreases) {
  // From random initial data of O(0.1) amplitude, eps = 0.2, F = 0. validation.md C5 expects monotone
  // decrease for dt <~ 0.1 with an explicit cubic; it holds here at the paper's dt = 0.5 too. Allowed
  // slack: 1e-13 of |L| for rounding in the sums. The end state is stripes: L/area -> -eps^2/6
  // (validation.md C2: -6.671289e-3 at eps = 0.2), below the squares' -eps^2/9.
  for (double dt : {0.1, 0.5})
    for (Scheme scheme : {Scheme::etd1, Scheme::etd2, Scheme::semi_implicit}) {
      sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::two_wavelengths(), 0.2, 0.0, dt, scheme, 3));
      s.set_random(0.3);
      double prev = s.lyapunov_density();
      const double start = prev;
      int increases = 0;
      for (int k = 0; k < int(300 / dt); ++k) {
        s.step();
        const double now = s.lyapunov_density();
        if (!(now <= prev + 1e-13 * std::fabs(prev))) ++increases;
        prev = now;
      }
      EXPECT_EQ(increases, 0) << sh::scheme_name(scheme) << " dt " << dt;
      EXPECT_LT(prev, start);
      EXPECT_LT(prev, -0.2 * 0.2 / 9) << sh::scheme_name(scheme) << " dt " << dt;
    }
}

TEST(ShDeterministic, StripesAlongYStayBoundedForThousandsOfSteps) {
  // Regression: stripes along y live in the kx = 0 column, whose rounding-level anti-Hermitian part is
  // invisible to the cubic and grew like e^{eps t} until it overflowed (t ~ 400 at eps = 0.2). The
  // forward transform now makes that column exactly Hermitian. 3000 steps = 1500 time units.
  sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::two_wavelengths(), 0.2, 0.0, 0.5, Scheme::etd1));
  s.set_stripes(1e-2, 0, 2);
  s.run(3000);
  const double lyap = s.lyapunov_density();
  EXPECT_TRUE(std::isfinite(lyap));
  EXPECT_NEAR(lyap, -0.2 * 0.2 / 6, 0.01 * 0.2 * 0.2 / 6);  // stripes: -eps^2/6 to O(eps) relative
  const auto spec = gather_spectrum(s);
  const int ny = s.grid().ny;
  for (int m : {0, s.grid().nx / 2})
    for (int n = 0; n < ny; ++n) {
      const Complex a = spec[m * ny + n], b = spec[m * ny + (ny - n) % ny];
      EXPECT_EQ(a.real(), b.real());
      EXPECT_EQ(a.imag(), -b.imag());
    }
}

namespace {

// kx index of the strongest mode of row ky = 0 (1-D patterns along x).
int dominant_kx(const sh::Solver& s) {
  const auto spec = gather_spectrum(s);
  int best = 1;
  for (int m = 1; m < s.grid().nxh(); ++m)
    if (std::norm(spec[m * s.grid().ny]) > std::norm(spec[best * s.grid().ny])) best = m;
  return best;
}

}  // namespace

TEST(ShDeterministic, EckhausUnstableStripesPhaseSlipIntoTheStableBand) {
  // validation.md C4 at eps = 0.2: the Eckhaus-stable band is [0.86986, 1.12555]. Stripes of k = 0.85
  // (40 wavelengths, a quasi-1-D box: ny = 2 with a strongly damped ky) plus 1e-6 noise must slip phases
  // until k lies in the band; stripes of k = 0.95 must stay. F = 0; the perturbation is the initial noise.
  const double eps = 0.2;
  for (double k : {0.85, 0.95}) {
    const double lx = 2 * core::pi * 40 / k, dx = lx / 320;
    sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::grid(320, 2, lx, 2 * dx), eps, 0.0, 0.5, Scheme::etd1));
    const double a = std::sqrt(4.0 / 3.0 * (eps - (1 - k * k) * (1 - k * k)));
    core::Philox rng(5, core::Stream::pattern_test);
    s.set_field([&](int i, int j) {
      return a * std::cos(2 * core::pi * 40 * i / 320.0) + 1e-6 * rng.normals(0, std::uint64_t(j * 320 + i))[0];
    });
    s.run(8000);  // 4000 time units
    const int m = dominant_kx(s);
    const double k_end = 2 * core::pi * m / lx;
    if (testsupport::rank() == 0) std::printf("k = %.2f: 40 -> %d wavelengths, k = %.4f\n", k, m, k_end);
    EXPECT_GE(k_end, 0.86986) << k;
    EXPECT_LE(k_end, 1.12555) << k;
    if (k == 0.95) {
      EXPECT_EQ(m, 40);  // inside the band: no phase slip
    } else {
      EXPECT_GT(m, 40);  // wavelengths were added
    }
  }
}

namespace {

// Growth rate of the zigzag mode of the stripes psi0 = sum_{n odd} a_n cos(n k x) (Galerkin, above) at
// wavenumber l along the stripes: the largest eigenvalue of the SH operator linearised about psi0,
// eps - (1 + Laplacian)^2 - 3 psi0^2, on perturbations g = e^{i l y} sum_{j odd} b_j sin(j k x) (the
// phase mode; multiplication by the even psi0^2 keeps the sine sector apart from the cosine, amplitude,
// sector). Matrix elements by quadrature on M points (exact), the eigenvalue by power iteration on the
// (its other eigenvalues are those of the harmonics, <= eps - (1 - 9 k^2)^2 + ...), by inverse iteration.
double zigzag_rate(double eps, double k, const std::vector<double>& a, double l) {
  const int M = 96, J = int(a.size());
  std::vector<double> psi2(M, 0.0);
  for (int p = 0; p < M; ++p) {
    double v = 0;
    for (int h = 0; h < J; ++h) v += a[h] * std::cos((2 * h + 1) * 2 * core::pi * p / M);
    psi2[p] = v * v;
  }
  std::vector<double> mat(J * J);
  for (int i = 0; i < J; ++i)
    for (int j = 0; j < J; ++j) {
      double q = 0;
      for (int p = 0; p < M; ++p)
        q += psi2[p] * std::sin((2 * i + 1) * 2 * core::pi * p / M) * std::sin((2 * j + 1) * 2 * core::pi * p / M);
      const double kj2 = (2 * j + 1) * (2 * j + 1) * k * k;
      mat[i * J + j] = (i == j ? eps - (1 - kj2 - l * l) * (1 - kj2 - l * l) : 0.0) - 3 * 2 * q / M;
    }
  // Inverse iteration with the shift mu = 0.1 above the top eigenvalue (|sigma| < 1e-2 here; the others
  // are below -50), Gaussian elimination with partial pivoting; the Rayleigh quotient of M at the end.
  const double mu = 0.1;
  std::vector<double> b(J, 1.0 / std::sqrt(double(J)));
  std::vector<double> shifted = mat;
  for (int i = 0; i < J; ++i) shifted[i * J + i] -= mu;
  for (int it = 0; it < 30; ++it) {
    const std::vector<double> x = solve_dense(shifted, b);
    double norm = 0;
    for (double v : x) norm += v * v;
    for (int i = 0; i < J; ++i) b[i] = x[i] / std::sqrt(norm);
  }
  double lambda = 0;
  for (int i = 0; i < J; ++i)
    for (int j = 0; j < J; ++j) lambda += b[i] * mat[i * J + j] * b[j];
  return lambda;
}

}  // namespace

TEST(ShDeterministic, ZigzagInstabilityGrowsAtTheFloquetRate) {
  // validation.md C4: stripes with k below the zigzag boundary k_zz ~ 1 - eps^2/1024 develop zigzags,
  // stripes with k > 1 do not. eps = 0.2; stripes along x (8 wavelengths, 12 points each) in a box
  // 2 pi 2 / 0.2 long along them, so that l = 0.1 n; 1e-6 noise seeds every mode. F = 0.
  // Amplitude-equation estimate (Newell-Whitehead-Segel, phase equation phi_t = 4 q phi_yy - phi_yyyy,
  // q = k - 1): sigma(l) = -4 q l^2 - l^4, at k = 0.98 1.6e-3 for l = 0.2 (the maximum), 7e-4 for l = 0.1,
  // < 0 from l = 0.283. The reference is the exact linear rate about the Galerkin stripes (zigzag_rate).
  // Measured: the power of the (k, +-l) modes, E(t), after the cosine (amplitude) sector has decayed
  // (rate ~ -2 eps): sigma = ln(E(t2)/E(t1)) / (2 (t2 - t1)) over t = 1000 ... 4000, where the zigzag
  // amplitude stays below 1e-3 of the stripes' (linear). Measured at dt = 0.5: etd2 within 0.07% of the
  // Floquet rate for the growing modes and 0.35% for the decaying l = 0.2 at k = 1.02 (tolerance 1% +
  // 5e-6); etd1, first order, is 5.1% fast for every mode (a uniform factor: tolerance 7% + 5e-6). The
  // amplitude-equation estimate is off by 2.5% at l = 0.2 (O(eps) corrections), so the Floquet
  // reference is what tells a wrong nonlinear coupling or a wrong Laplacian symbol from the physics.
  const double eps = 0.2;
  for (double k : {0.98, 1.02}) {
    const auto a = galerkin_stripes(eps, 6, k);
    const double lx = 2 * core::pi * 8 / k, ly = 2 * core::pi * 2 / 0.2;
    const int nx = 96, ny = 80;
    for (Scheme scheme : {Scheme::etd1, Scheme::etd2}) {
      sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::grid(nx, ny, lx, ly), eps, 0.0, 0.5, scheme));
      core::Philox rng(7, core::Stream::pattern_test);
      s.set_field([&](int i, int j) {
        double v = 0;
        for (int h = 0; h < int(a.size()); ++h) v += a[h] * std::cos((2 * h + 1) * 2 * core::pi * 8 * i / nx);
        return v + 1e-6 * rng.normals(0, std::uint64_t(j * nx + i))[0];
      });
      const double t1 = 1000, t2 = 4000;
      auto power = [&](int n) {
        const auto spec = gather_spectrum(s);
        return std::norm(spec[8 * ny + n]) + std::norm(spec[8 * ny + ny - n]);
      };
      s.run(std::int64_t(t1 / 0.5));
      std::vector<double> e1, e2;
      for (int n = 1; n <= 4; ++n) e1.push_back(power(n));
      s.run(std::int64_t((t2 - t1) / 0.5));
      for (int n = 1; n <= 4; ++n) e2.push_back(power(n));
      for (int n = 1; n <= 4; ++n) {
        const double l = 0.1 * n, ref = zigzag_rate(eps, k, a, l);
        const double got = std::log(e2[n - 1] / e1[n - 1]) / (2 * (t2 - t1));
        if (testsupport::rank() == 0)
          std::printf("zigzag k = %.2f %s l = %.1f: rate %.4e (Floquet %.4e, amplitude equation %.4e)\n", k,
                      sh::scheme_name(scheme).c_str(), l, got, ref, -4 * (k - 1) * l * l - l * l * l * l);
        // A mode decaying faster than ~6e-3 is below the products of the growing ones (l = 0.4 follows
        // the square of l = 0.2 at twice its rate) or at round-off by t1: it is not compared.
        if (ref < -6e-3) continue;
        const double tol = (scheme == Scheme::etd2 ? 0.01 : 0.07) * std::fabs(ref) + 5e-6;
        EXPECT_NEAR(got, ref, tol) << sh::scheme_name(scheme) << " k " << k << " l " << l;
        if (k < 1 && n <= 2) {
          EXPECT_GT(got, 0.0) << "no zigzag growth at l = " << l;
        }
        if (k > 1) {
          EXPECT_LT(got, 0.0) << "zigzag growth at k > 1, l = " << l;
        }
      }
    }
  }
}

TEST(ShDeterministic, StripesApproachSaturationAlongTheAmplitudeEquation) {
  // validation.md C3: a single mode at k = 1 (two wavelengths in the box: its linear rate is exactly
  // eps) obeys, to O(eps) relative, dA/dt = eps A - (3/4) A^3, i.e.
  //   A(t)^2 = A_inf^2 / [1 + (A_inf^2 / A0^2 - 1) e^{-2 eps t}],  A_inf^2 = 4 eps / 3,
  // with A^2 = 2 <psi^2>; eps = 0.05, A0 = 1e-2 (the midpoint of the sigmoid at t ~ 52), the worst
  // relative error of A^2 at t = 10, 20, ..., 200. Measured: etd2 4.7e-4 (dt = 0.5) and 2.6e-4 (0.05),
  // the latter the amplitude equation's own error (the third harmonic's feedback); etd1 1.40e-2 and
  // 1.44e-3, semi_implicit 6.0e-2 and 5.8e-3: first order in dt (the cubic is explicit, and the
  // semi-implicit factor 1/(1 - eps dt) is not e^{eps dt}). So: validation.md's 1 % for etd2 at both
  // steps and for every scheme at dt = 0.05, and the first-order schemes' error falling 10x with dt
  // (ratio within [6, 15]): a wrong nonlinear step or a timing error of one step breaks one of them.
  const double eps = 0.05, a0 = 1e-2, ainf2 = 4 * eps / 3;
  for (Scheme scheme : {Scheme::etd1, Scheme::etd2, Scheme::semi_implicit}) {
    double err[2];
    const double dts[2] = {0.5, 0.05};
    for (int d = 0; d < 2; ++d) {
      const double dt = dts[d];
      sh::Solver s(MPI_COMM_WORLD, shtest::settings(shtest::two_wavelengths(), eps, 0.0, dt, scheme));
      s.set_stripes(a0, 2);
      double worst = 0;
      const std::int64_t per = std::llround(10 / dt);
      for (int k = 1; k <= 20; ++k) {
        s.run(per);
        const double t = s.time();
        const double expect = ainf2 / (1 + (ainf2 / (a0 * a0) - 1) * std::exp(-2 * eps * t));
        worst = std::max(worst, std::fabs(2 * shtest::psi2_parseval(s) / expect - 1));
      }
      err[d] = worst;
      if (testsupport::rank() == 0)
        std::printf("C3 %s dt %.2f: worst relative error of A^2 over t = 10..200: %.3e\n",
                    sh::scheme_name(scheme).c_str(), dt, worst);
    }
    EXPECT_LT(err[1], 0.01) << sh::scheme_name(scheme);
    if (scheme == Scheme::etd2) {
      EXPECT_LT(err[0], 0.01);
    } else {
      EXPECT_GT(err[0] / err[1], 6.0) << sh::scheme_name(scheme);
      EXPECT_LT(err[0] / err[1], 15.0) << sh::scheme_name(scheme);
    }
  }
}
