#include "sh/gaussian.hpp"

#include <cmath>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sh {

namespace {

constexpr int layers = 256;
constexpr double tail_r = 3.6541528853610088;    // start of the tail (256 layers)
constexpr double layer_area = 0.00492867323399;  // area of each layer and of the base strip

struct Tables {
  double x[layers + 1];  // layer edges: x[0] = base strip width, x[1] = r, decreasing to x[256] = 0
  double f[layers + 1];  // exp(-x^2/2) at the edges
  Tables() {
    const double fr = std::exp(-0.5 * tail_r * tail_r);
    x[0] = layer_area / fr;
    x[1] = tail_r;
    for (int i = 2; i < layers; ++i)
      x[i] = std::sqrt(-2.0 * std::log(layer_area / x[i - 1] + std::exp(-0.5 * x[i - 1] * x[i - 1])));
    x[layers] = 0.0;
    for (int i = 0; i <= layers; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

// Uniform in [0, 1) from the top 53 bits; in (0, 1] for logarithms.
inline double unit(std::uint64_t w) {
  return double(std::int64_t(w >> 11)) * 0x1.0p-53;
}  // signed: one instruction
inline double unit_open(std::uint64_t w) {
  return (double(std::int64_t(w >> 11)) + 1.0) * 0x1.0p-53;
}

}  // namespace

// The slow path of normal k: word w was rejected by the rectangle test; retry until accepted.
static double ziggurat_slow(const core::Philox& rng, std::uint64_t a, std::uint64_t b, int k, std::uint64_t w) {
  const Tables& t = tables();
  for (std::uint64_t attempt = 1;; ++attempt) {
    const int i = int(w & 0xff);
    const double sign = (w & 0x100) ? -1.0 : 1.0;
    const double x = unit(w) * t.x[i];
    if (x < t.x[i + 1]) return sign * x;  // (a retry word can be accepted at once)
    // Fresh words for this normal from counter (a, b + (4 attempt + k) 2^52).
    const auto more = rng.bits(a, b + ((4 * attempt + std::uint64_t(k)) << 52));
    if (i == 0) {  // the base strip beyond r: sample the tail exactly (Marsaglia 1964)
      const double xx = -std::log(unit_open(more[0])) / tail_r;
      const double yy = -std::log(unit_open(more[1]));
      if (2.0 * yy > xx * xx) return sign * (tail_r + xx);
    } else if (t.f[i + 1] + unit(more[0]) * (t.f[i] - t.f[i + 1]) < std::exp(-0.5 * x * x)) {
      return sign * x;
    }
    w = more[2 + (attempt & 1)];  // a new layer/sign/uniform word for the next attempt
  }
}

std::array<double, 4> ziggurat_normals(const core::Philox& rng, std::uint64_t a, std::uint64_t b) {
  static const Tables& t = tables();
  const auto w = rng.bits(a, b);
  std::array<double, 4> z{};
  int rejected = 0;
  // Fast path for all four words (98.8 % each): inside the layer's rectangle below the next edge.
  for (int k = 0; k < 4; ++k) {
    const int i = int(w[k] & 0xff);
    const double x = unit(w[k]) * t.x[i];
    z[k] = (w[k] & 0x100) ? -x : x;
    rejected |= (x < t.x[i + 1] ? 0 : 1) << k;
  }
  if (rejected)
    for (int k = 0; k < 4; ++k)
      if (rejected & (1 << k)) z[k] = ziggurat_slow(rng, a, b, k, w[k]);
  return z;
}

// ---- Philox4x32 words (32 bits per normal) ----

namespace {

// 1024 layers: 10 bits choose the layer, bit 10 the sign, bits 11-31 the 21-bit uniform m. With 4x
// the layers of the 64-bit variant the rectangle test fails 0.43 % of the time instead of 1.5 %, which
// matters because a failure costs ~40 ns (a scalar Philox call, often an exp) against ~1 ns.
constexpr int layers32 = 1024;
constexpr int layer_bits = 10, sign_bit = 1 << layer_bits, m_shift = layer_bits + 1;
// r of the 1024-layer ziggurat: with v = r f(r) + the tail area, layers of area v from r upwards close
// exactly at f(0) = 1 (solved by bisection; residual of the closing condition 4e-14).
constexpr double tail_r32 = 4.038849846109505;
// Layer widths in fixed point, X = ceil(x 2^28) < 2^31, so that a word's value is an exact integer
// product: |z| = m X 2^-49 (m < 2^21, so m X < 2^52 converts to double exactly), and one 64-bit table
// entry holds both the width and the rectangle threshold: SIMD kernels need one gather per word, not
// two (the gathers were half of the kernel's time). Rounding the widths up keeps every rectangle
// covering its layer; it enlarges a rectangle's area by less than 2^-28/x[i] relative (measured:
// at most 1.2e-8, median 1.2e-9), which distorts the density by that much -- far below the value grid
// of a 21-bit uniform (spacing 2^-21 = 5e-7 of the layer width), which the 32-bit words accept anyway.
constexpr double width_unit = 0x1.0p-28, value_unit = 0x1.0p-49;  // 2^-49 = 2^-28 2^-21

struct Tables32 {
  double x[layers32 + 1];  // ideal layer edges: x[0] = base strip width, x[1] = r, decreasing to x[1024] = 0
  double f[layers32 + 1];  // exp(-x^2/2) at the edges: the layers' vertical bounds (wedge test)
  // entry[i] = K << 32 | X: X the fixed-point width of layer i; K the rectangle threshold, the first m
  // with m X 2^-49 >= x[i+1] (the product is monotone in m), so the rectangle test is m < K exactly.
  std::uint64_t entry[layers32];
  Tables32() {
    const double fr = std::exp(-0.5 * tail_r32 * tail_r32);
    const double area = tail_r32 * fr + std::sqrt(0.5 * core::pi) * std::erfc(tail_r32 / std::sqrt(2.0));
    x[0] = area / fr;
    x[1] = tail_r32;
    for (int i = 2; i < layers32; ++i)
      x[i] = std::sqrt(-2.0 * std::log(std::min(1.0, area / x[i - 1] + std::exp(-0.5 * x[i - 1] * x[i - 1]))));
    x[layers32] = 0.0;
    for (int i = 0; i <= layers32; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
    for (int i = 0; i < layers32; ++i) {
      const auto w = std::uint64_t(std::ceil(x[i] / width_unit));
      std::uint64_t lo = 0, hi = std::uint64_t(1) << (32 - m_shift);  // the first failing m lies in [lo, hi]
      while (lo < hi) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        if (double(mid * w) * value_unit < x[i + 1])
          lo = mid + 1;
        else
          hi = mid;
      }
      entry[i] = (lo << 32) | w;
    }
  }
};

const Tables32& tables32() {
  static const Tables32 t;
  return t;
}

// A uniform from 53 bits of two words, in [0, 1) and (0, 1].
inline std::uint64_t join53(std::uint32_t hi, std::uint32_t lo) {
  return (std::uint64_t(hi) << 21) | (lo >> 11);
}
inline double unit53(std::uint64_t m) {
  return double(std::int64_t(m)) * 0x1.0p-53;
}
inline double unit53_open(std::uint64_t m) {
  return (double(std::int64_t(m)) + 1.0) * 0x1.0p-53;
}

// The value of word w and whether it passes the rectangle test. The SIMD kernels do the same
// operations: the integer product m X, its exact conversion to double, the scaling by 2^-49 and the
// sign as bit 63.
inline bool fast32(const Tables32& t, std::uint32_t w, double& z) {
  const std::uint64_t e = t.entry[w & (layers32 - 1)];
  const std::uint64_t m = w >> m_shift;
  const double mag = double(std::int64_t(m * (e & 0xffffffffu))) * value_unit;
  std::uint64_t bits;
  std::memcpy(&bits, &mag, sizeof bits);
  bits ^= std::uint64_t(w & sign_bit) << (63 - layer_bits);
  std::memcpy(&z, &bits, sizeof z);
  return m < (e >> 32);
}

// Normal k of counter (a, b) whose word w failed the rectangle test. Attempt s takes its wedge/tail
// uniforms from counter (a, b + (8 s + 2 k) 2^52) and, if rejected again, its next word from
// (a, b + (8 s + 2 k + 1) 2^52). (Slots repeat only after 511 consecutive rejections, probability
// 0.01^511.)
double slow32(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b, int k, std::uint32_t w) {
  const Tables32& t = tables32();
  for (std::uint64_t attempt = 1;; ++attempt) {
    double z;
    if (fast32(t, w, z)) return z;  // (a retry word can be accepted at once)
    const std::uint32_t i = w & (layers32 - 1);
    const double x = std::fabs(z);
    const std::uint64_t slot = 8 * attempt + 2 * std::uint64_t(k);
    const auto u = rng.bits(a, b + (slot << 52));
    if (i == 0) {  // the base strip beyond r: sample the tail exactly (Marsaglia 1964)
      const double xx = -std::log(unit53_open(join53(u[0], u[1]))) / tail_r32;
      const double yy = -std::log(unit53_open(join53(u[2], u[3])));
      if (2.0 * yy > xx * xx) return (w & sign_bit) ? -(tail_r32 + xx) : tail_r32 + xx;
    } else if (t.f[i + 1] + unit53(join53(u[0], u[1])) * (t.f[i] - t.f[i + 1]) < std::exp(-0.5 * x * x)) {
      return z;
    }
    w = rng.bits(a, b + ((slot + 1) << 52))[0];
  }
}

inline void normals32(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b, double* z) {
  const Tables32& t = tables32();
  const auto w = rng.bits(a, b);
  for (int k = 0; k < 4; ++k)
    if (!fast32(t, w[k], z[k])) z[k] = slow32(rng, a, b, k, w[k]);
}

void block_generic(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out) {
  for (std::size_t j = 0; j < count; ++j) normals32(rng, a, b0 + j, out + 4 * j);
}

// ---- Box-Muller without tables (philox4x32_bm) ----
// One pair per two words (u, v), in single precision with polynomials of our own, so that the SIMD
// kernels and this scalar reference give the same bits: every operation is an IEEE single operation
// (fmaf, sqrtf, exact conversions, bit operations), evaluated in the same order (-ffp-contract=off).
//   U = (floor(u / 2^8) + 1) 2^-24 in (0, 1]: x = U 2^24 = 2^e m with m in [1/sqrt2, sqrt2) (exponent and
//   mantissa bits, then halved where m >= sqrt2), so ln U = (e - 24) ln2 + ln m, ln m = f P(f), f = m - 1,
//   P of degree 8 (Estrin);  r = sqrt(-2 ln U) <= 5.77.
//   theta = (pi/2) (q + t): q the top two bits of v, t = bits 6-29 of v over 2^24 in [0, 1); sin and cos of
//   (pi/2) t as t S(t^2) and C(t^2) (degrees 4 and 5 in t^2), rotated into quadrant q by swaps and signs.
//   z0 = r cos theta, z1 = r sin theta, then converted to double (exactly).
// Coefficients: least-squares fits on Chebyshev nodes, rounded to single. Largest error against a double
// Box-Muller of the same words 9.2e-7 absolute (3.2e-7 relative in r): the single precision's rounding.
// Normal k of counter (a, b): pair k / 2 from words 2 (k / 2) and 2 (k / 2) + 1, component k % 2.
constexpr float bm_ln[9] = {0x1.000000p+0f,  -0x1.fffff8p-2f, 0x1.555790p-2f,  -0x1.0005a6p-2f, 0x1.98b80ap-3f,
                            -0x1.5329bep-3f, 0x1.322850p-3f,  -0x1.26729ep-3f, 0x1.6626eap-4f};
constexpr float bm_sin[5] = {0x1.921fb6p+0f, -0x1.4abbc6p-1f, 0x1.46693cp-4f, -0x1.3259fap-8f, 0x1.3e7abap-13f};
constexpr float bm_cos[6] = {0x1.000000p+0f,  -0x1.3bd3ccp+0f, 0x1.03c1e6p-2f,
                             -0x1.55d0b4p-6f, 0x1.e12f3cp-11f, -0x1.901bcap-16f};
constexpr float bm_ln2 = 0x1.62e430p-1f, bm_sqrt2 = 0x1.6a09e6p+0f;

namespace bm_scalar {
#define BM_FN inline
using VF = float;
using VI = std::uint32_t;
using VM = bool;
inline VF fset(float c) {
  return c;
}
inline VI iset(int c) {
  return VI(c);
}
inline VF cvt(VI i) {
  return float(std::int32_t(i));  // signed, as the SIMD conversions (e < 0)
}
inline VI fbits(VF f) {
  VI u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
inline VF bitsf(VI u) {
  VF f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
inline VI iadd(VI a, VI b) {
  return a + b;
}
inline VI isub(VI a, VI b) {
  return a - b;
}
inline VI iand(VI a, VI b) {
  return a & b;
}
inline VI ior(VI a, VI b) {
  return a | b;
}
inline VI ixor(VI a, VI b) {
  return a ^ b;
}
inline VI isrl(VI a, int n) {
  return a >> n;
}
inline VI isll(VI a, int n) {
  return a << n;
}
inline VF fmul(VF a, VF b) {
  return a * b;
}
inline VF fsub(VF a, VF b) {
  return a - b;
}
inline VF ffma(VF a, VF b, VF c) {
  return std::fmaf(a, b, c);
}
inline VF fsqrt(VF a) {
  return std::sqrt(a);
}
inline VM ge(VF a, VF b) {
  return a >= b;
}
inline VM has_bit(VI v, int bit) {
  return (v >> bit) & 1u;
}
inline VF fsel(VM m, VF a, VF b) {
  return m ? a : b;
}
inline VI isel(VM m, VI a, VI b) {
  return m ? a : b;
}
#include "sh/box_muller_lanes.inc"
#undef BM_FN
}  // namespace bm_scalar

inline void box_muller_pair(std::uint32_t u, std::uint32_t v, double* z) {
  float z0, z1;
  bm_scalar::box_muller_lanes(u, v, z0, z1);
  z[0] = double(z0);
  z[1] = double(z1);
}

inline void box_muller4(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b, double* z) {
  const auto w = rng.bits(a, b);
  box_muller_pair(w[0], w[1], z);
  box_muller_pair(w[2], w[3], z + 2);
}

void bm_block_generic(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out) {
  for (std::size_t j = 0; j < count; ++j) box_muller4(rng, a, b0 + j, out + 4 * j);
}

#if defined(__x86_64__)
constexpr std::uint32_t philox_m0 = 0xD2511F53, philox_m1 = 0xCD9E8D57;  // Random123's Philox4x32 constants
constexpr std::uint32_t philox_w0 = 0x9E3779B9, philox_w1 = 0xBB67AE85;

// hi and lo halves of the 32 x 32 -> 64-bit products m x, 8 lanes.
__attribute__((target("avx2"), always_inline)) inline void mulhilo8(__m256i m, __m256i x, __m256i& hi, __m256i& lo) {
  const __m256i even = _mm256_mul_epu32(x, m);                        // lanes 0, 2, 4, 6
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(x, 32), m);  // lanes 1, 3, 5, 7
  lo = _mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xaa);
  hi = _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xaa);
}

// Normals of one word index for 8 counters: the values (two vectors of 4 lanes) and a bit mask of the
// lanes that failed the rectangle test (the operations of fast32, 4 lanes of 64 bits at a time).
__attribute__((target("avx2"), always_inline)) inline __m256d value4(__m256i e, __m256i m64, __m256i sign64) {
  // m X < 2^52: or-ing the exponent of 2^52 into its bits and subtracting 2^52 converts it exactly.
  const __m256i p = _mm256_mul_epu32(m64, e);  // low 32 bits of each lane: m X
  const __m256d mag = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(p, _mm256_set1_epi64x(0x4330000000000000))),
                                    _mm256_set1_pd(0x1.0p52));
  return _mm256_xor_pd(_mm256_mul_pd(mag, _mm256_set1_pd(value_unit)), _mm256_castsi256_pd(sign64));
}

__attribute__((target("avx2"), always_inline)) inline unsigned ziggurat8(const Tables32& t, __m256i w, __m256d& z_lo,
                                                                         __m256d& z_hi) {
  const __m256i layer = _mm256_and_si256(w, _mm256_set1_epi32(layers32 - 1));
  const __m256i m = _mm256_srli_epi32(w, m_shift);
  const __m256i sign = _mm256_slli_epi32(_mm256_and_si256(w, _mm256_set1_epi32(sign_bit)), 31 - layer_bits);
  const auto* table = reinterpret_cast<const long long*>(t.entry);
  const __m256i ones = _mm256_set1_epi64x(-1);
  unsigned accept = 0;
  for (int h = 0; h < 2; ++h) {
    const __m128i l = h ? _mm256_extracti128_si256(layer, 1) : _mm256_castsi256_si128(layer);
    const __m256i e = _mm256_mask_i32gather_epi64(_mm256_setzero_si256(), table, l, ones, 8);
    const __m256i m64 = _mm256_cvtepu32_epi64(h ? _mm256_extracti128_si256(m, 1) : _mm256_castsi256_si128(m));
    const __m256i s64 = _mm256_slli_epi64(
        _mm256_cvtepu32_epi64(h ? _mm256_extracti128_si256(sign, 1) : _mm256_castsi256_si128(sign)), 32);
    const __m256i pass = _mm256_cmpgt_epi64(_mm256_srli_epi64(e, 32), m64);
    accept |= unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(pass))) << (4 * h);
    (h ? z_hi : z_lo) = value4(e, m64, s64);
  }
  return ~accept & 0xffu;
}

// out[4 j + k] for 4 counters from rows r_k (lane j = counter j): a 4 x 4 transpose.
__attribute__((target("avx2"), always_inline)) inline void store4x4(double* out, __m256d r0, __m256d r1, __m256d r2,
                                                                    __m256d r3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  _mm256_storeu_pd(out + 0, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(out + 4, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(out + 8, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_storeu_pd(out + 12, _mm256_permute2f128_pd(t1, t3, 0x31));
}

// Philox4x32-10 of 8 consecutive counters (b0 + c + lane) in 32-bit lanes: the key schedule once per block.
struct Philox8 {
  __m256i m0, m1, k0[10], k1[10], iota;
  r123::Philox4x32::ctr_type c0;
  __attribute__((target("avx2"))) Philox8(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0)
      : c0(core::Philox4x32::counter(a, b0)) {
    const auto key = rng.key();
    m0 = _mm256_set1_epi32(int(philox_m0));
    m1 = _mm256_set1_epi32(int(philox_m1));
    for (int r = 0; r < 10; ++r) {
      k0[r] = _mm256_set1_epi32(int(key[0] + std::uint32_t(r) * philox_w0));
      k1[r] = _mm256_set1_epi32(int(key[1] + std::uint32_t(r) * philox_w1));
    }
    iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  }
  // Words x0..x3 of counters b0 + c .. b0 + c + 7.
  __attribute__((target("avx2"), always_inline)) inline void words(std::size_t c, __m256i& x0, __m256i& x1, __m256i& x2,
                                                                   __m256i& x3) const {
    x0 = _mm256_add_epi32(_mm256_set1_epi32(int(c0[0] + std::uint32_t(c))), iota);
    x1 = _mm256_set1_epi32(int(c0[1]));
    x2 = _mm256_set1_epi32(int(c0[2]));
    x3 = _mm256_set1_epi32(int(c0[3]));
    for (int r = 0; r < 10; ++r) {
      __m256i hi0, lo0, hi1, lo1;
      mulhilo8(m0, x0, hi0, lo0);
      mulhilo8(m1, x2, hi1, lo1);
      x0 = _mm256_xor_si256(_mm256_xor_si256(hi1, x1), k0[r]);
      x1 = lo1;
      x2 = _mm256_xor_si256(_mm256_xor_si256(hi0, x3), k1[r]);
      x3 = lo0;
    }
  }
};

// Philox4x32-10 for 8 consecutive counters per iteration (the low counter word must not wrap inside
// the block: the caller checks), then the ziggurat's fast path; the few failed words go to slow32.
// A last, partial iteration computes 8 counters and keeps the first ones (the others are discarded).
__attribute__((target("avx2"))) void block_avx2(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0,
                                                std::size_t count, double* out) {
  const Tables32& t = tables32();
  const Philox8 philox(rng, a, b0);
  alignas(32) double tail[32];  // the last, partial iteration: only its first count - c counters are kept
  for (std::size_t c = 0; c < count; c += 8) {
    const bool partial = c + 8 > count;
    const unsigned valid = partial ? (1u << (count - c)) - 1 : 0xffu;
    __m256i x0, x1, x2, x3;
    philox.words(c, x0, x1, x2, x3);
    __m256d z[4][2];
    unsigned rej[4];
    rej[0] = ziggurat8(t, x0, z[0][0], z[0][1]) & valid;
    rej[1] = ziggurat8(t, x1, z[1][0], z[1][1]) & valid;
    rej[2] = ziggurat8(t, x2, z[2][0], z[2][1]) & valid;
    rej[3] = ziggurat8(t, x3, z[3][0], z[3][1]) & valid;
    double* o = partial ? tail : out + 4 * c;
    store4x4(o, z[0][0], z[1][0], z[2][0], z[3][0]);
    store4x4(o + 16, z[0][1], z[1][1], z[2][1], z[3][1]);
    if (partial) {
      std::memcpy(out + 4 * c, tail, sizeof(double) * 4 * (count - c));
      o = out + 4 * c;  // the rejected words below are all in the kept part
    }
    if (rej[0] | rej[1] | rej[2] | rej[3]) {
      alignas(32) std::uint32_t w[4][8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(w[0]), x0);
      _mm256_store_si256(reinterpret_cast<__m256i*>(w[1]), x1);
      _mm256_store_si256(reinterpret_cast<__m256i*>(w[2]), x2);
      _mm256_store_si256(reinterpret_cast<__m256i*>(w[3]), x3);
      for (int k = 0; k < 4; ++k)
        for (unsigned bits = rej[k]; bits; bits &= bits - 1) {
          const int j = __builtin_ctz(bits);
          o[4 * j + k] = slow32(rng, a, b0 + c + std::size_t(j), k, w[k][j]);
        }
    }
  }
}

// Box-Muller of 8 word pairs (box_muller_lanes.inc with 8 lanes; AVX2 + FMA).
namespace bm_avx2 {
#define BM_FN __attribute__((target("avx2,fma"), always_inline)) inline
using VF = __m256;
using VI = __m256i;
using VM = __m256;  // all-ones lanes
BM_FN VF fset(float c) {
  return _mm256_set1_ps(c);
}
BM_FN VI iset(int c) {
  return _mm256_set1_epi32(c);
}
BM_FN VF cvt(VI i) {
  return _mm256_cvtepi32_ps(i);
}
BM_FN VI fbits(VF f) {
  return _mm256_castps_si256(f);
}
BM_FN VF bitsf(VI i) {
  return _mm256_castsi256_ps(i);
}
BM_FN VI iadd(VI a, VI b) {
  return _mm256_add_epi32(a, b);
}
BM_FN VI isub(VI a, VI b) {
  return _mm256_sub_epi32(a, b);
}
BM_FN VI iand(VI a, VI b) {
  return _mm256_and_si256(a, b);
}
BM_FN VI ior(VI a, VI b) {
  return _mm256_or_si256(a, b);
}
BM_FN VI ixor(VI a, VI b) {
  return _mm256_xor_si256(a, b);
}
BM_FN VI isrl(VI a, int n) {
  return _mm256_srli_epi32(a, n);
}
BM_FN VI isll(VI a, int n) {
  return _mm256_slli_epi32(a, n);
}
BM_FN VF fmul(VF a, VF b) {
  return _mm256_mul_ps(a, b);
}
BM_FN VF fsub(VF a, VF b) {
  return _mm256_sub_ps(a, b);
}
BM_FN VF ffma(VF a, VF b, VF c) {
  return _mm256_fmadd_ps(a, b, c);
}
BM_FN VF fsqrt(VF a) {
  return _mm256_sqrt_ps(a);
}
BM_FN VM ge(VF a, VF b) {
  return _mm256_cmp_ps(a, b, _CMP_GE_OQ);
}
BM_FN VM has_bit(VI v, int bit) {
  return _mm256_castsi256_ps(_mm256_srai_epi32(_mm256_slli_epi32(v, 31 - bit), 31));
}
BM_FN VF fsel(VM m, VF a, VF b) {
  return _mm256_blendv_ps(b, a, m);
}
BM_FN VI isel(VM m, VI a, VI b) {
  return _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b), _mm256_castsi256_ps(a), m));
}
#include "sh/box_muller_lanes.inc"
#undef BM_FN
}  // namespace bm_avx2

// Philox4x32-10 as in block_avx2, then the Box-Muller lanes of the word pairs (w0, w1) and (w2, w3).
__attribute__((target("avx2,fma"))) void bm_block_avx2(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0,
                                                       std::size_t count, double* out) {
  const Philox8 philox(rng, a, b0);
  alignas(32) double tail[32];
  for (std::size_t c = 0; c < count; c += 8) {
    const bool partial = c + 8 > count;
    __m256i x0, x1, x2, x3;
    philox.words(c, x0, x1, x2, x3);
    __m256 z[4];
    bm_avx2::box_muller_lanes(x0, x1, z[0], z[1]);
    bm_avx2::box_muller_lanes(x2, x3, z[2], z[3]);
    double* o = partial ? tail : out + 4 * c;
    for (int h = 0; h < 2; ++h) {
      __m256d d[4];
      for (int k = 0; k < 4; ++k)
        d[k] = _mm256_cvtps_pd(h ? _mm256_extractf128_ps(z[k], 1) : _mm256_castps256_ps128(z[k]));
      store4x4(o + 16 * h, d[0], d[1], d[2], d[3]);
    }
    if (partial) std::memcpy(out + 4 * c, tail, sizeof(double) * 4 * (count - c));
  }
}

// The same with AVX-512F, 16 counters per iteration held as two vectors of 8 counters, each counter
// word in the low half of a 64-bit lane (the "split" form): _mm512_mul_epu32 then gives a round's
// 32 x 32 -> 64-bit product of all 8 lanes at once, hi is one shift, lo is the product itself (its
// high half is ignored by the next multiply), and a round's two xors are one ternary-logic op: 6 ops
// per round per vector, against 9 for 16 counters in 32-bit lanes, and a shorter dependency chain.
// The words then stay in 64-bit lanes for the ziggurat (64-bit gather indices, no widening), and the
// value is formed as the double 8 + m X 2^-49 (the product or-ed into the mantissa of 8) minus 8,
// exactly m X 2^-49 as before. 3.99 -> 3.65 ns per counter (docs/benchmarks.md, 2026-12-24). The rare
// failed words (0.43 %; some word of an iteration's 64 in 24 % of the iterations) are finished after
// the loop from a list that each iteration appends to without a branch.
// GCC 12 warns falsely about the _mm512_undefined_*() placeholders inside its own AVX-512 intrinsics
// (GCC bug 105593); nothing here reads an uninitialised value.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define SH_AVX512 __attribute__((target("avx512f")))
// One Philox round on 8 counters in split form.
SH_AVX512 __attribute__((always_inline)) inline void round8(__m512i& x0, __m512i& x1, __m512i& x2, __m512i& x3,
                                                            __m512i m0, __m512i m1, __m512i k0, __m512i k1) {
  const __m512i p0 = _mm512_mul_epu32(x0, m0), p1 = _mm512_mul_epu32(x2, m1);
  x0 = _mm512_ternarylogic_epi64(_mm512_srli_epi64(p1, 32), x1, k0, 0x96);  // hi1 ^ x1 ^ k0
  x1 = p1;                                                                  // lo1 (high half ignored)
  x2 = _mm512_ternarylogic_epi64(_mm512_srli_epi64(p0, 32), x3, k1, 0x96);  // hi0 ^ x3 ^ k1
  x3 = p0;                                                                  // lo0
}

// Philox4x32-10 of 16 consecutive counters (b0 + c + 8 h + lane) as two vectors of 8 in split form.
struct Philox16 {
  __m512i m0, m1, k0[10], k1[10], iota;
  r123::Philox4x32::ctr_type c0;
  SH_AVX512 Philox16(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0)
      : c0(core::Philox4x32::counter(a, b0)) {
    const auto key = rng.key();
    m0 = _mm512_set1_epi64(philox_m0);
    m1 = _mm512_set1_epi64(philox_m1);
    for (int r = 0; r < 10; ++r) {
      k0[r] = _mm512_set1_epi64(std::uint32_t(key[0] + std::uint32_t(r) * philox_w0));
      k1[r] = _mm512_set1_epi64(std::uint32_t(key[1] + std::uint32_t(r) * philox_w1));
    }
    iota = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  }
  SH_AVX512 __attribute__((always_inline)) inline void words(std::size_t c, __m512i (&x)[2][4]) const {
    const __m512i first = _mm512_add_epi64(_mm512_set1_epi64(std::uint32_t(c0[0] + std::uint32_t(c))), iota);
    for (int h = 0; h < 2; ++h) {
      x[h][0] = _mm512_add_epi64(first, _mm512_set1_epi64(8 * h));
      x[h][1] = _mm512_set1_epi64(c0[1]);
      x[h][2] = _mm512_set1_epi64(c0[2]);
      x[h][3] = _mm512_set1_epi64(c0[3]);
    }
    for (int r = 0; r < 10; ++r)
      for (int h = 0; h < 2; ++h) round8(x[h][0], x[h][1], x[h][2], x[h][3], m0, m1, k0[r], k1[r]);
  }
};

// Values of the 8 words in the low halves of w's lanes, and the mask of those that pass the rectangle
// test (bit 2 l for lane l: a 32-bit compare of the low halves).
SH_AVX512 __attribute__((always_inline)) inline __mmask16 ziggurat8x64(const Tables32& t, __m512i w, __m512d& z) {
  const __m512i e = _mm512_i64gather_epi64(_mm512_and_si512(w, _mm512_set1_epi64(layers32 - 1)),
                                           reinterpret_cast<const long long*>(t.entry), 8);
  const __m512i m = _mm512_srli_epi32(w, m_shift);  // low halves: m (21 bits)
  const __mmask16 pass = _mm512_mask_cmplt_epu32_mask(0x5555, m, _mm512_srli_epi64(e, 32));
  const __m512i p = _mm512_mul_epu32(m, e);  // m X < 2^52
  const __m512d mag = _mm512_sub_pd(_mm512_castsi512_pd(_mm512_or_si512(p, _mm512_set1_epi64(0x4020000000000000))),
                                    _mm512_set1_pd(8.0));
  // The sign, bit 10 of the word, moved to bit 63 and xor-ed in: mag ^ (s & 2^63).
  z = _mm512_castsi512_pd(_mm512_ternarylogic_epi64(_mm512_castpd_si512(mag), _mm512_slli_epi64(w, 63 - layer_bits),
                                                    _mm512_set1_epi64(std::int64_t(std::uint64_t(1) << 63)), 0x78));
  return pass;
}

// out[4 j + k] for 8 counters from rows r_k (lane j = counter j).
SH_AVX512 __attribute__((always_inline)) inline void store4x8(double* out, __m512d r0, __m512d r1, __m512d r2,
                                                              __m512d r3) {
  // (r0[j], r1[j]) pairs for j = 0..3 and 4..7, then the pairs of (r2, r3) interleaved with them.
  const __m512i pair_lo = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11),
                pair_hi = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
  const __m512i quad_a = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11),
                quad_b = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  const __m512d a_lo = _mm512_permutex2var_pd(r0, pair_lo, r1), a_hi = _mm512_permutex2var_pd(r0, pair_hi, r1);
  const __m512d b_lo = _mm512_permutex2var_pd(r2, pair_lo, r3), b_hi = _mm512_permutex2var_pd(r2, pair_hi, r3);
  _mm512_storeu_pd(out + 0, _mm512_permutex2var_pd(a_lo, quad_a, b_lo));
  _mm512_storeu_pd(out + 8, _mm512_permutex2var_pd(a_lo, quad_b, b_lo));
  _mm512_storeu_pd(out + 16, _mm512_permutex2var_pd(a_hi, quad_a, b_hi));
  _mm512_storeu_pd(out + 24, _mm512_permutex2var_pd(a_hi, quad_b, b_hi));
}

SH_AVX512 void block_avx512(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count,
                            double* out) {
  constexpr int V = 2;  // vectors of 8 counters per iteration (1: 4.5 ns per counter, 4: 4.4, 2: 3.7)
  constexpr std::size_t per = 8 * std::size_t(V);  // counters per iteration
  const Tables32& t = tables32();
  const Philox16 philox(rng, a, b0);
  struct Failed {
    alignas(64) std::uint64_t words[V][4][8];
    std::uint64_t rejected[V];
    std::size_t c;
  };
  constexpr std::size_t list_cap = 8;
  alignas(64) Failed failed[list_cap + 1];
  std::size_t listed = 0;
  auto finish = [&] {
    for (std::size_t f = 0; f < listed; ++f)
      for (int h = 0; h < V; ++h)
        for (std::uint64_t bits = failed[f].rejected[h]; bits; bits &= bits - 1) {
          const int bit = __builtin_ctzll(bits), k = bit / 16, l = (bit % 16) / 2;
          const std::size_t j = failed[f].c + std::size_t(8 * h + l);
          out[4 * j + std::size_t(k)] = slow32(rng, a, b0 + j, k, std::uint32_t(failed[f].words[h][k][l]));
        }
    listed = 0;
  };
  alignas(64) double tail[4 * per];  // the last, partial iteration: only its first count - c counters are kept
  for (std::size_t c = 0; c < count; c += per) {
    const bool partial = c + per > count;
    const std::size_t valid = partial ? count - c : per;
    __m512i x[V][4];
    philox.words(c, x);
    double* o = partial ? tail : out + 4 * c;
    Failed& slot = failed[listed];
    std::uint64_t any = 0;
    for (int h = 0; h < V; ++h) {
      __m512d z[4];
      std::uint64_t pass = 0;
      for (int k = 0; k < 4; ++k) {
        pass |= std::uint64_t(ziggurat8x64(t, x[h][k], z[k])) << (16 * k);
        _mm512_store_si512(slot.words[h][k], x[h][k]);
      }
      store4x8(o + 32 * h, z[0], z[1], z[2], z[3]);
      std::uint64_t keep = 0x5555555555555555u;
      if (partial) {
        keep = 0;
        for (int l = 0; l < 8; ++l)
          if (std::size_t(8 * h + l) < valid) keep |= std::uint64_t(0x0001000100010001) << (2 * l);
      }
      slot.rejected[h] = ~pass & keep;
      any |= slot.rejected[h];
    }
    slot.c = c;
    listed += any != 0;
    if (partial) std::memcpy(out + 4 * c, tail, sizeof(double) * 4 * valid);
    if (listed == list_cap) finish();  // (after the iteration's values are stored)
  }
  finish();
}

// Box-Muller of 16 word pairs (box_muller_lanes.inc with 16 lanes; AVX-512F has FMA).
namespace bm_avx512 {
#define BM_FN SH_AVX512 __attribute__((always_inline)) inline
using VF = __m512;
using VI = __m512i;
using VM = __mmask16;
BM_FN VF fset(float c) {
  return _mm512_set1_ps(c);
}
BM_FN VI iset(int c) {
  return _mm512_set1_epi32(c);
}
BM_FN VF cvt(VI i) {
  return _mm512_cvtepi32_ps(i);
}
BM_FN VI fbits(VF f) {
  return _mm512_castps_si512(f);
}
BM_FN VF bitsf(VI i) {
  return _mm512_castsi512_ps(i);
}
BM_FN VI iadd(VI a, VI b) {
  return _mm512_add_epi32(a, b);
}
BM_FN VI isub(VI a, VI b) {
  return _mm512_sub_epi32(a, b);
}
BM_FN VI iand(VI a, VI b) {
  return _mm512_and_si512(a, b);
}
BM_FN VI ior(VI a, VI b) {
  return _mm512_or_si512(a, b);
}
BM_FN VI ixor(VI a, VI b) {
  return _mm512_xor_si512(a, b);
}
BM_FN VI isrl(VI a, int n) {
  return _mm512_srli_epi32(a, unsigned(n));
}
BM_FN VI isll(VI a, int n) {
  return _mm512_slli_epi32(a, unsigned(n));
}
BM_FN VF fmul(VF a, VF b) {
  return _mm512_mul_ps(a, b);
}
BM_FN VF fsub(VF a, VF b) {
  return _mm512_sub_ps(a, b);
}
BM_FN VF ffma(VF a, VF b, VF c) {
  return _mm512_fmadd_ps(a, b, c);
}
BM_FN VF fsqrt(VF a) {
  return _mm512_sqrt_ps(a);
}
BM_FN VM ge(VF a, VF b) {
  return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ);
}
BM_FN VM has_bit(VI v, int bit) {
  return _mm512_test_epi32_mask(v, _mm512_set1_epi32(int(1u << bit)));
}
BM_FN VF fsel(VM m, VF a, VF b) {
  return _mm512_mask_blend_ps(m, b, a);
}
BM_FN VI isel(VM m, VI a, VI b) {
  return _mm512_mask_blend_epi32(m, b, a);
}
#include "sh/box_muller_lanes.inc"
#undef BM_FN
}  // namespace bm_avx512

// Philox4x32-10 as in block_avx512 (16 counters in split form), the words packed into 32-bit lanes, then
// the Box-Muller lanes of (w0, w1) and (w2, w3), converted to double and transposed into counter order.
SH_AVX512 void bm_block_avx512(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count,
                               double* out) {
  constexpr std::size_t per = 16;
  const Philox16 philox(rng, a, b0);
  const __m512i low_halves = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  alignas(64) double tail[4 * per];
  for (std::size_t c = 0; c < count; c += per) {
    const bool partial = c + per > count;
    __m512i x[2][4];
    philox.words(c, x);
    __m512i w[4];  // word k of the 16 counters, one per 32-bit lane
    for (int k = 0; k < 4; ++k) w[k] = _mm512_permutex2var_epi32(x[0][k], low_halves, x[1][k]);
    __m512 z[4];
    bm_avx512::box_muller_lanes(w[0], w[1], z[0], z[1]);
    bm_avx512::box_muller_lanes(w[2], w[3], z[2], z[3]);
    double* o = partial ? tail : out + 4 * c;
    for (int h = 0; h < 2; ++h) {
      __m512d d[4];
      for (int k = 0; k < 4; ++k)
        d[k] = _mm512_cvtps_pd(h ? _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(z[k]), 1))
                                 : _mm512_castps512_ps256(z[k]));
      store4x8(o + 32 * h, d[0], d[1], d[2], d[3]);
    }
    if (partial) std::memcpy(out + 4 * c, tail, sizeof(double) * 4 * (count - c));
  }
}
#undef SH_AVX512
#pragma GCC diagnostic pop
#endif

}  // namespace

bool isa_available(Isa isa) {
  switch (isa) {
    case Isa::generic:
      return true;
    case Isa::avx2:
#if defined(__x86_64__)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
    case Isa::avx512:
#if defined(__x86_64__)
      return __builtin_cpu_supports("avx512f");
#else
      return false;
#endif
  }
  return false;
}

Isa best_isa() {
  static const Isa best = isa_available(Isa::avx512) ? Isa::avx512
                          : isa_available(Isa::avx2) ? Isa::avx2
                                                     : Isa::generic;
  return best;
}

std::string isa_name(Isa isa) {
  return isa == Isa::avx512 ? "avx512" : isa == Isa::avx2 ? "avx2" : "generic";
}

std::array<double, 4> ziggurat_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b) {
  std::array<double, 4> z{};
  normals32(rng, a, b, z.data());
  return z;
}

namespace {

using BlockKernel = void (*)(const core::Philox4x32&, std::uint64_t, std::uint64_t, std::size_t, double*);

// The kernel of `isa` where this CPU runs it (AVX2 kernels that need FMA: `avx2_fma`) and the block does
// not wrap the low counter word (the SIMD kernels keep the high word fixed within a call); else the
// scalar one.
void run_block(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out, Isa isa,
               BlockKernel avx512, BlockKernel avx2, bool avx2_fma, BlockKernel generic) {
#if defined(__x86_64__)
  const bool no_wrap = (b0 & 0xffffffffu) + count <= (std::uint64_t(1) << 32);
  if (isa == Isa::avx512 && no_wrap && isa_available(Isa::avx512)) return avx512(rng, a, b0, count, out);
  if (isa == Isa::avx2 && no_wrap && isa_available(Isa::avx2) && (!avx2_fma || __builtin_cpu_supports("fma")))
    return avx2(rng, a, b0, count, out);
#else
  (void)isa, (void)avx512, (void)avx2, (void)avx2_fma;
#endif
  generic(rng, a, b0, count, out);
}

}  // namespace

void ziggurat_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out,
                      Isa isa) {
#if defined(__x86_64__)
  run_block(rng, a, b0, count, out, isa, block_avx512, block_avx2, false, block_generic);
#else
  run_block(rng, a, b0, count, out, isa, nullptr, nullptr, false, block_generic);
#endif
}

std::array<double, 4> box_muller_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b) {
  std::array<double, 4> z{};
  box_muller4(rng, a, b, z.data());
  return z;
}

void box_muller_normals(const core::Philox4x32& rng, std::uint64_t a, std::uint64_t b0, std::size_t count, double* out,
                        Isa isa) {
#if defined(__x86_64__)
  run_block(rng, a, b0, count, out, isa, bm_block_avx512, bm_block_avx2, true, bm_block_generic);
#else
  run_block(rng, a, b0, count, out, isa, nullptr, nullptr, true, bm_block_generic);
#endif
}

}  // namespace sh
