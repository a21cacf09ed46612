// Tests for kspin/core/random.hpp: reproducible streams and unbiased bounded draws.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace kspin;

TEST_CASE("Rng: the same seed gives the same stream and streams differ", "[core][random]") {
  Rng a(42), b(42), c(43);
  std::vector<std::uint64_t> sa, sb, sc;
  for (int i = 0; i < 100; ++i) {
    sa.push_back(a());
    sb.push_back(b());
    sc.push_back(c());
  }
  CHECK(sa == sb);
  CHECK(sa != sc);
  Rng s0 = Rng::stream(42, 0), s1 = Rng::stream(42, 1), s0_again = Rng::stream(42, 0);
  CHECK(s0() == s0_again());
  CHECK(Rng::stream(42, 0)() != s1());
}

TEST_CASE("Rng: bounded draws stay in range and are close to uniform", "[core][random]") {
  Rng rng(7);
  std::vector<int> counts(10, 0);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t k = rng.uniform_index(10);
    REQUIRE(k < 10);
    ++counts[k];
  }
  for (const int count : counts) CHECK(std::abs(count - 10000) < 500);  // ~5 standard deviations
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t k = rng.uniform_int(-3, 3);
    REQUIRE((k >= -3 && k <= 3));
    const double u = rng.uniform01();
    REQUIRE((u >= 0 && u < 1));
  }
  CHECK(rng.uniform_index(1) == 0);
}
