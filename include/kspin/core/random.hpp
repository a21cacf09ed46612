// kspin/core/random.hpp - a small, fast, fully specified random generator, so that the same seed
// gives the same stream on every platform and standard library (std::uniform_*_distribution is
// implementation-defined).
//
// Every stochastic part of kspin (Max-Cut starts and searches, MIMO channels and starts, RL
// networks, environments and exploration, the test data) draws from kspin::Rng through the free
// functions below, whose arithmetic is written out here, so a seed gives the same numbers with any
// standard library. (standard_normal calls std::log, std::sqrt and std::cos: glibc's are
// correctly rounded in practice, other libms may differ in the last bit.)
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace kspin {

namespace detail {
__extension__ typedef unsigned __int128 uint128;  // GCC and Clang; __extension__ keeps -Wpedantic quiet
}  // namespace detail

// xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64.
class Rng {
 public:
  using result_type = std::uint64_t;
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    for (std::uint64_t& word : state_) word = splitmix64(seed);
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, bound) for bound >= 1 (Lemire's multiply-shift with rejection: unbiased).
  std::uint64_t uniform_index(std::uint64_t bound) {
    detail::uint128 product = static_cast<detail::uint128>((*this)()) * bound;
    auto low = static_cast<std::uint64_t>(product);
    if (low < bound) {
      const std::uint64_t threshold = (0 - bound) % bound;
      while (low < threshold) {
        product = static_cast<detail::uint128>((*this)()) * bound;
        low = static_cast<std::uint64_t>(product);
      }
    }
    return static_cast<std::uint64_t>(product >> 64);
  }
  // Uniform in [low, high] (inclusive), low <= high.
  std::int64_t uniform_int(std::int64_t low, std::int64_t high) {
    return low + static_cast<std::int64_t>(uniform_index(static_cast<std::uint64_t>(high - low) + 1));
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }
  bool bernoulli(double probability) { return uniform01() < probability; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_[4];
};

// The one seed-stream derivation of kspin: the seed of stream `stream` (a trial, a thread's search,
// an environment copy, a channel) from one user seed, as Rng(mix_seed(seed, stream)). The
// SplitMix64 finalizer decorrelates seeds and streams that differ in few bits (seed, seed + 1).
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

// Standard normal by the Box-Muller transform: two uniforms per call, the second value of the
// pair is dropped, so the stream position depends only on the number of calls.
inline double standard_normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform01();  // in (0, 1]
  const double u2 = rng.uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Fills `out` column by column with standard normals (cast to its scalar).
template <class Derived> void fill_standard_normal(Rng& rng, const Eigen::MatrixBase<Derived>& out_const) {
  Eigen::MatrixBase<Derived>& out = const_cast<Eigen::MatrixBase<Derived>&>(out_const);  // Eigen's idiom for writable expressions
  using S = typename Derived::Scalar;
  for (Eigen::Index j = 0; j < out.cols(); ++j)
    for (Eigen::Index i = 0; i < out.rows(); ++i) out(i, j) = static_cast<S>(standard_normal(rng));
}

}  // namespace kspin
