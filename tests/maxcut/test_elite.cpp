// Tests for kspin/maxcut/elite.hpp: distinct members, the distance rule, and the crossover.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::maxcut;

namespace {
Spins random_spins(std::size_t n, Rng& rng) {
  Spins spins(n);
  for (auto& s : spins) s = (rng() >> 63) ? 1 : -1;
  return spins;
}
Spins flipped(Spins spins) {
  for (auto& s : spins) s = static_cast<std::int8_t>(-s);
  return spins;
}
}  // namespace

TEST_CASE("the elite pool keeps distinct partitions and replaces the worst", "[maxcut][elite]") {
  Rng rng(1);
  ElitePool pool(3);
  const Spins a = random_spins(400, rng), b = random_spins(400, rng), c = random_spins(400, rng),
              d = random_spins(400, rng);
  CHECK(pool.insert(a, 10));
  CHECK_FALSE(pool.insert(a, 10));           // the same partition
  CHECK_FALSE(pool.insert(flipped(a), 10));  // x and -x are the same cut
  CHECK(pool.insert(b, 12));
  CHECK(pool.insert(c, 11));
  CHECK_FALSE(pool.insert(d, 9));  // full, and worse than every member
  CHECK(pool.insert(d, 13));       // replaces the worst (a, 10)
  REQUIRE(pool.size() == 3);
  double total = 0;
  for (Index i = 0; i < 3; ++i) {
    total += pool.cut(i);
    CHECK(pool.spins(i)[0] == 1);  // stored with x_0 = +1
  }
  CHECK(total == 36);
  REQUIRE_INVALID(ElitePool(0), "ElitePool", "capacity");
}

TEST_CASE("a near copy may only replace the member it is close to", "[maxcut][elite]") {
  Rng rng(2);
  ElitePool pool(4);
  const Spins a = random_spins(1000, rng), b = random_spins(1000, rng);
  pool.insert(a, 100);
  pool.insert(b, 50);
  Spins near_a = a;
  for (int i = 1; i <= 5; ++i) near_a[i] = static_cast<std::int8_t>(-near_a[i]);  // distance 5 < 10
  CHECK_FALSE(pool.insert(near_a, 99));  // not better than a: rejected although the pool has room
  CHECK(pool.insert(near_a, 101));       // better: takes a's place
  CHECK(pool.size() == 2);
  CHECK((pool.cut(0) == 101 || pool.cut(1) == 101));
}

TEST_CASE("the crossover keeps what both parents agree on", "[maxcut][elite]") {
  Rng rng(3);
  ElitePool pool(2);
  Spins a = random_spins(300, rng), b = a;
  for (std::size_t i = 0; i < 300; i += 3) b[i] = static_cast<std::int8_t>(-b[i]);
  pool.insert(a, 1);
  pool.insert(flipped(b), 2);  // stored as the other sign of b: the crossover aligns it again
  Spins child;
  int differing_kept_a = 0;
  for (int round = 0; round < 10; ++round) {
    pool.crossover(rng, child);
    REQUIRE(child.size() == 300);
    for (std::size_t i = 0; i < 300; ++i) {
      // The child is aligned with one of the parents (whichever was drawn first).
      const std::int8_t sign = child[1] == a[1] ? 1 : -1;
      if (i % 3 != 0) REQUIRE(child[i] == sign * a[i]);
      else differing_kept_a += child[i] == sign * a[i];
    }
  }
  CHECK(differing_kept_a > 300);  // about half of the 10 x 100 differing positions
  CHECK(differing_kept_a < 700);
  ElitePool single(2);
  single.insert(a, 1);
  REQUIRE_INVALID(single.crossover(rng, child), "needs at least 2 members");
}
