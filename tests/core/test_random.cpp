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
  Rng s0(mix_seed(42, 0)), s1(mix_seed(42, 1)), s0_again(mix_seed(42, 0));
  CHECK(s0() == s0_again());
  CHECK(Rng(mix_seed(42, 0))() != s1());
  CHECK(mix_seed(42, 0) != mix_seed(43, 0));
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

// Pinned values: every stream of kspin is specified arithmetic on these draws, so a change here
// (a new generator, another seeding, another normal transform) changes every seeded result of the
// library. The numbers were printed once from this implementation.
TEST_CASE("Rng and its draws give the pinned values on every platform", "[core][random]") {
  Rng raw(1);
  CHECK(raw() == 12966619160104079557ull);
  CHECK(raw() == 9600361134598540522ull);
  CHECK(raw() == 10590380919521690900ull);
  Rng unit(2);
  CHECK(uniform01(unit) == 0.10217911323039464);
  CHECK(uniform01(unit) == 0.72551728851515596);
  CHECK(uniform01(unit) == 0.18396244547340834);
  // Box-Muller calls libm's log, sqrt and cos: exact on glibc, a few ulp elsewhere at most.
  Rng normal(3);
  CHECK(standard_normal(normal) == Approx(-0.97210685145616649).epsilon(1e-15));
  CHECK(standard_normal(normal) == Approx(-0.68584709753340989).epsilon(1e-15));
  CHECK(standard_normal(normal) == Approx(-0.84865633672494656).epsilon(1e-15));
  Rng index(5);
  CHECK(uniform_index(index, 1000) == 288);
  CHECK(uniform_index(index, 1000) == 602);
  CHECK(uniform_index(index, 1000) == 649);
  CHECK(mix_seed(6, 2) == 1039343067777871686ull);
}
