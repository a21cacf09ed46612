// The seeded random stream (kspin/rl/random.hpp).
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;

TEST_CASE("the same seed gives the same stream and another seed another", "[rl][random]") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = uniform01(a);
    CHECK(x == uniform01(b));
    CHECK(x >= 0.0);
    CHECK(x < 1.0);
  }
  Rng d(42);
  bool differs = false;
  for (int i = 0; i < 10; ++i) differs = differs || uniform01(c) != uniform01(d);
  CHECK(differs);
  a.reseed(7);
  Rng e(7);
  CHECK(standard_normal(a) == standard_normal(e));
  CHECK(mix_seed(1, 0) != mix_seed(1, 1));
  CHECK(mix_seed(1, 0) != mix_seed(2, 0));
}

TEST_CASE("uniform and normal draws have the right moments", "[rl][random]") {
  Rng rng(3);
  const int n = 200000;
  double sum = 0, square = 0, uniform_sum = 0;
  std::vector<int> counts(5, 0);
  for (int i = 0; i < n; ++i) {
    const double z = standard_normal(rng);
    sum += z;
    square += z * z;
    uniform_sum += uniform(rng, -2.0, 4.0);
    ++counts[uniform_index(rng, 5)];
  }
  // 5 standard errors
  CHECK(std::abs(sum / n) < 5.0 / std::sqrt(n));
  CHECK(std::abs(square / n - 1.0) < 5.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(uniform_sum / n - 1.0) < 5.0 * std::sqrt(3.0 / n));
  for (int count : counts) CHECK(std::abs(count - n / 5.0) < 5.0 * std::sqrt(n * 0.2 * 0.8));
}
