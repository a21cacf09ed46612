// kspin/rl/random.hpp - the random draws of kspin::rl, all from core's seeded generator
// (kspin::Rng, kspin/core/random.hpp): the same seed gives the same numbers on every compiler and
// platform, because no std:: distribution is used.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/rl/common.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace kspin::rl {

using Rng = ::kspin::Rng;

// SplitMix64 finalizer: decorrelates seeds that differ in few bits (seed, seed + 1, ...); derives
// the seed of environment copy `stream` from one user seed.
constexpr std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream = 0) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Uniform on [0, 1) (53 random bits).
inline double uniform01(Rng& rng) { return rng.uniform01(); }

// Uniform on [low, high).
inline double uniform(Rng& rng, double low, double high) { return low + (high - low) * rng.uniform01(); }

// Uniform integer in [0, count), count >= 1 (unbiased).
inline std::uint64_t uniform_index(Rng& rng, std::uint64_t count) { return rng.uniform_index(count); }

// Standard normal by the Box-Muller transform (one draw per call; the second value is dropped so
// the stream position depends only on the number of calls).
inline double standard_normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform01();  // in (0, 1]
  const double u2 = rng.uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

template <class Derived> void fill_standard_normal(Rng& rng, const Eigen::MatrixBase<Derived>& out_const) {
  Eigen::MatrixBase<Derived>& out = const_cast<Eigen::MatrixBase<Derived>&>(out_const);
  using S = typename Derived::Scalar;
  for (Index j = 0; j < out.cols(); ++j)
    for (Index i = 0; i < out.rows(); ++i) out(i, j) = static_cast<S>(standard_normal(rng));
}

}  // namespace kspin::rl
