#pragma once
// Counter-based random numbers: Random123 Philox4x64-10 (core::Philox) and Philox4x32-10
// (core::Philox4x32, for hot paths that need only 32 bits per number). A draw is a pure function of its key and
// counter, (seed, stream) and (a, b) -- e.g. a = step or cycle, b = global grid index, mode index or
// particle id -- so a run gives the same numbers on any number of ranks, in any order, and after a
// restart (no generator state to save).
#include <Random123/philox.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"

namespace core {

// One stream per purpose, so two uses of the same seed never share numbers.
enum class Stream : std::uint64_t {
  sh_noise = 1,
  sh_initial = 2,
  md_initial = 3,
  md_velocity = 4,
  continuum_initial = 5,
  pattern_test = 6,
  fit = 7,
  continuum_state_noise = 8,
};

class Philox {
 public:
  Philox(std::uint64_t seed, Stream stream) : m_key{{seed, static_cast<std::uint64_t>(stream)}} {}

  std::array<std::uint64_t, 4> bits(std::uint64_t a, std::uint64_t b) const {
    r123::Philox4x64 gen;
    r123::Philox4x64::ctr_type c{{a, b, 0, 0}};
    auto r = gen(c, m_key);
    return {r[0], r[1], r[2], r[3]};
  }

  // Four uniforms in the open interval (0, 1): 53 random bits, offset by half a step.
  std::array<double, 4> uniforms(std::uint64_t a, std::uint64_t b) const {
    auto r = bits(a, b);
    std::array<double, 4> u{};
    for (int i = 0; i < 4; ++i) u[i] = (static_cast<double>(r[i] >> 11) + 0.5) * 0x1.0p-53;
    return u;
  }

  // Four independent standard normals (Box-Muller on the two uniform pairs).
  std::array<double, 4> normals(std::uint64_t a, std::uint64_t b) const {
    auto u = uniforms(a, b);
    std::array<double, 4> z{};
    for (int i = 0; i < 2; ++i) {
      const double r = std::sqrt(-2.0 * std::log(u[2 * i]));
      const double th = 2.0 * pi * u[2 * i + 1];
      z[2 * i] = r * std::cos(th);
      z[2 * i + 1] = r * std::sin(th);
    }
    return z;
  }

 private:
  r123::Philox4x64::key_type m_key;
};

// Philox4x32-10: four 32-bit words per call, several times cheaper per call than Philox4x64-10 and
// vectorisable with 32-bit lanes. Same contract as Philox: a pure function of (seed, stream) and the
// counter (a, b). The 64-bit key packs seed (< 2^53, which the scene's seed range guarantees) and
// stream (< 2^11) injectively: key = {seed bits 0-31, seed bits 32-52 | stream << 21}. The counter
// words are {b bits 0-31, b bits 32-63, a bits 0-31, a bits 32-63}. key() and counter() expose the
// layout so that a block (SIMD) implementation can reproduce bits() exactly.
class Philox4x32 {
 public:
  static constexpr std::uint64_t seed_limit = std::uint64_t(1) << 53;

  Philox4x32(std::uint64_t seed, Stream stream) {
    const auto st = static_cast<std::uint64_t>(stream);
    if (seed >= seed_limit || st >= (1u << 11))
      throw Error("Philox4x32: seed " + std::to_string(seed) + " must be < 2^53 (stream < 2^11)");
    m_key = {{static_cast<std::uint32_t>(seed),
              static_cast<std::uint32_t>(seed >> 32) | static_cast<std::uint32_t>(st << 21)}};
  }

  const r123::Philox4x32::key_type& key() const { return m_key; }
  static r123::Philox4x32::ctr_type counter(std::uint64_t a, std::uint64_t b) {
    return {{static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b >> 32), static_cast<std::uint32_t>(a),
             static_cast<std::uint32_t>(a >> 32)}};
  }

  std::array<std::uint32_t, 4> bits(std::uint64_t a, std::uint64_t b) const {
    r123::Philox4x32 gen;
    auto r = gen(counter(a, b), m_key);
    return {r[0], r[1], r[2], r[3]};
  }

 private:
  r123::Philox4x32::key_type m_key;
};

}  // namespace core
