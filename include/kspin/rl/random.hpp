// kspin/rl/random.hpp - the seeded random stream every stochastic part of kspin::rl draws from.
//
// std::mt19937_64 is specified bit for bit by the C++ standard, but the std:: distributions are
// not, so the uniform and normal draws are written here: the same seed gives the same numbers
// on every compiler and platform.
#pragma once

#include "kspin/rl/common.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

namespace kspin::rl {

// SplitMix64 finalizer: decorrelates seeds that differ in few bits (seed, seed + 1, ...), used to
// derive the seeds of environment copies and network layers from one user seed.
constexpr std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream = 0) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

struct Rng {
  std::mt19937_64 engine{0};
  explicit Rng(std::uint64_t seed = 0) : engine(mix_seed(seed)) {}
  void reseed(std::uint64_t seed) { engine.seed(mix_seed(seed)); }
};

// Uniform on [0, 1): the top 53 bits of one 64-bit draw.
inline double uniform01(Rng& rng) { return static_cast<double>(rng.engine() >> 11) * 0x1.0p-53; }

// Uniform on [low, high).
inline double uniform(Rng& rng, double low, double high) { return low + (high - low) * uniform01(rng); }

// Uniform integer in [0, count), count >= 1 (rejection sampling, no modulo bias).
inline std::uint64_t uniform_index(Rng& rng, std::uint64_t count) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % count;
  std::uint64_t draw = rng.engine();
  while (draw >= limit) draw = rng.engine();
  return draw % count;
}

// Standard normal by the Box-Muller transform (one draw per call; the second value is dropped so
// the stream position depends only on the number of calls).
inline double standard_normal(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // in (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

template <class Derived> void fill_standard_normal(Rng& rng, const Eigen::MatrixBase<Derived>& out_const) {
  Eigen::MatrixBase<Derived>& out = const_cast<Eigen::MatrixBase<Derived>&>(out_const);
  using S = typename Derived::Scalar;
  for (Index j = 0; j < out.cols(); ++j)
    for (Index i = 0; i < out.rows(); ++i) out(i, j) = static_cast<S>(standard_normal(rng));
}

}  // namespace kspin::rl
