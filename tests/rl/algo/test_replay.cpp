// The replay buffer and prioritized sampling (kspin/rl/algo/replay.hpp) against brute force.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include "kspin/rl/algo/replay.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace kspin;
using namespace kspin::rl;

namespace {
ReplayParameters replay_parameters(Index capacity, bool prioritized, double alpha = 0.6) {
  ReplayParameters p;
  p.capacity = capacity;
  p.prioritized = prioritized;
  p.alpha = alpha;
  return p;
}

// Transition t: observation (t, -t), action 10 t, reward t, next observation (t + 1, -t - 1).
void add(ReplayBuffer& buffer, int t, bool terminated = false) {
  Vector<double> observation(2), action(1), next(2);
  observation << t, -t;
  action << 10.0 * t;
  next << t + 1, -t - 1;
  add_transition(buffer, observation, action, static_cast<double>(t), next, terminated);
}

ReplayBuffer filled(Index capacity, bool prioritized, int count, double alpha = 0.6) {
  ReplayBuffer buffer = make_replay_buffer(replay_parameters(capacity, prioritized, alpha), 2, 1);
  for (int t = 0; t < count; ++t) add(buffer, t);
  return buffer;
}
}  // namespace

TEST_CASE("the sum tree's totals, minima and prefix search match brute force under random updates", "[rl][replay]") {
  const Index capacity = 13;  // not a power of two: unused leaves
  SumTree tree = make_sum_tree(capacity);
  CHECK(tree.leaves == 16);
  std::vector<double> priorities(capacity, 0.0);
  std::vector<bool> set(capacity, false);
  Rng rng(7);
  for (int round = 0; round < 300; ++round) {
    const Index leaf = static_cast<Index>(uniform_index(rng, capacity));
    priorities[static_cast<std::size_t>(leaf)] = round % 17 == 0 ? 0.0 : uniform(rng, 0.01, 5.0);
    set_priority(tree, leaf, priorities[static_cast<std::size_t>(leaf)]);
    set[static_cast<std::size_t>(leaf)] = true;
    double total = 0, smallest = std::numeric_limits<double>::infinity();  // the min over leaves ever set
    for (std::size_t i = 0; i < priorities.size(); ++i) {
      total += priorities[i];
      if (set[i]) smallest = std::min(smallest, priorities[i]);
    }
    CHECK(tree_total(tree) == Approx(total).epsilon(1e-12));
    CHECK(tree_min(tree) == smallest);
    if (total <= 0) continue;
    for (int q = 0; q < 5; ++q) {
      const double mass = uniform(rng, 0.0, total);
      Index expected = 0;
      double prefix = 0;
      for (Index i = 0; i < capacity; ++i) {
        if (prefix + priorities[static_cast<std::size_t>(i)] > mass) {
          expected = i;
          break;
        }
        prefix += priorities[static_cast<std::size_t>(i)];
      }
      CHECK(find_prefix(tree, mass) == expected);
    }
  }
  // a mass at the total (rounding) lands on the last leaf with positive priority, never on an empty one
  const Index last = find_prefix(tree, tree_total(tree));
  CHECK(tree_priority(tree, last) > 0);
}

TEST_CASE("prioritized sampling frequencies match p_i / sum p", "[rl][replay]") {
  const Index n = 8;
  ReplayBuffer buffer = filled(n, true, static_cast<int>(n), 0.7);
  std::vector<Index> all(n);
  Vector<double> td(n);
  for (Index i = 0; i < n; ++i) {
    all[static_cast<std::size_t>(i)] = i;
    td[i] = 0.1 + 0.5 * static_cast<double>(i % 5) - (i % 2 ? 0.3 : 0.0);  // some negative: |delta| is used
  }
  update_priorities(buffer, all, td);
  Vector<double> expected(n);
  for (Index i = 0; i < n; ++i) expected[i] = std::pow(std::abs(td[i]) + 1e-6, 0.7);
  expected /= expected.sum();

  Rng rng(11);
  ReplaySample sample;
  Vector<double> counts = Vector<double>::Zero(n);
  const int batches = 4000;
  const Index batch = 25;  // 100k samples
  for (int k = 0; k < batches; ++k) {
    sample_replay(buffer, batch, 0.5, rng, sample);
    for (Index slot : sample.indices) counts[slot] += 1;
  }
  const double total = static_cast<double>(batches * batch);
  double chi_square = 0;
  for (Index i = 0; i < n; ++i) {
    const double e = expected[i] * total;
    chi_square += (counts[i] - e) * (counts[i] - e) / e;
  }
  // 7 degrees of freedom: P(chi^2 > 30) ~ 1e-4; stratification makes it smaller still
  CHECK(chi_square < 30.0);
}

TEST_CASE("importance weights equal (N P(i))^-beta / max_j (N P(j))^-beta", "[rl][replay]") {
  const Index n = 6;
  ReplayBuffer buffer = filled(10, true, static_cast<int>(n));  // not full: N = 6 of 10 slots
  std::vector<Index> all{0, 1, 2, 3, 4, 5};
  Vector<double> td(n);
  td << 0.5, -2.0, 0.01, 1.0, 3.0, -0.2;
  update_priorities(buffer, all, td);
  Vector<double> p(n);
  for (Index i = 0; i < n; ++i) p[i] = std::pow(std::abs(td[i]) + 1e-6, 0.6);
  const double total = p.sum();
  const double beta = 0.7;
  double max_weight = 0;
  for (Index j = 0; j < n; ++j) max_weight = std::max(max_weight, std::pow(n * p[j] / total, -beta));
  Rng rng(3);
  ReplaySample sample;
  sample_replay(buffer, 50, beta, rng, sample);
  for (Index b = 0; b < 50; ++b) {
    const Index i = sample.indices[static_cast<std::size_t>(b)];
    REQUIRE(i < n);
    CHECK(sample.weights[b] == Approx(std::pow(n * p[i] / total, -beta) / max_weight).epsilon(1e-12));
    CHECK(sample.rewards[b] == static_cast<double>(i));  // the transition stored in slot i
  }
  CHECK(buffer.max_priority == Approx(p.maxCoeff()));
  // new transitions get the largest priority seen
  add(buffer, 100);
  CHECK(tree_priority(buffer.tree, 6) == buffer.max_priority);
  CHECK(replay_beta(buffer.parameters, 0.0) == 0.4);
  CHECK(replay_beta(buffer.parameters, 0.5) == Approx(0.7));
  CHECK(replay_beta(buffer.parameters, 2.0) == 1.0);
}

TEST_CASE("the ring overwrites the oldest transition first", "[rl][replay]") {
  for (bool prioritized : {false, true}) {
    ReplayBuffer buffer = filled(3, prioritized, 5);
    CHECK(buffer.size == 3);
    CHECK(buffer.next == 2);
    CHECK(buffer.rewards[0] == 3.0);  // 0 then 3
    CHECK(buffer.rewards[1] == 4.0);  // 1 then 4
    CHECK(buffer.rewards[2] == 2.0);
    CHECK(buffer.observations(1, 1) == -4.0);
    CHECK(buffer.next_observations(0, 1) == 5.0);
    add(buffer, 5, true);
    CHECK(buffer.rewards[2] == 5.0);
    CHECK(buffer.terminated[2] == 1.0);
    CHECK(buffer.terminated[1] == 0.0);
    CHECK(buffer.next == 0);
  }
}

TEST_CASE("uniform sampling covers the stored transitions with unit weights", "[rl][replay]") {
  ReplayBuffer buffer = filled(16, false, 5);
  Rng rng(1);
  ReplaySample sample;
  std::vector<int> seen(5, 0);
  for (int k = 0; k < 200; ++k) {
    sample_replay(buffer, 8, 0.4, rng, sample);
    CHECK(sample.weights.isOnes());
    for (Index slot : sample.indices) {
      REQUIRE(slot < 5);
      ++seen[static_cast<std::size_t>(slot)];
    }
  }
  for (int count : seen) CHECK(count > 200);  // 1600 draws, 320 expected each
}

TEST_CASE("the same seed draws the same samples", "[rl][replay]") {
  for (bool prioritized : {false, true}) {
    const ReplayBuffer buffer = filled(32, prioritized, 20);
    Rng a(5), b(5), c(6);
    ReplaySample sa, sb, sc;
    sample_replay(buffer, 16, 0.4, a, sa);
    sample_replay(buffer, 16, 0.4, b, sb);
    sample_replay(buffer, 16, 0.4, c, sc);
    CHECK(sa.indices == sb.indices);
    CHECK(sa.observations == sb.observations);
    CHECK(sa.weights == sb.weights);
    CHECK(sa.indices != sc.indices);
  }
}

TEST_CASE("bad replay parameters and inputs throw naming the field", "[rl][replay]") {
  ReplayParameters p;
  p.alpha = -0.1;
  REQUIRE_INVALID(p.validate(), "ReplayParameters", "alpha");
  p = ReplayParameters{};
  p.beta0 = 1.5;
  REQUIRE_INVALID(p.validate(), "beta0");
  p = ReplayParameters{};
  p.capacity = 0;
  REQUIRE_INVALID(make_replay_buffer(p, 2, 1), "capacity");
  p = ReplayParameters{};
  p.epsilon = 0;
  REQUIRE_INVALID(p.validate(), "epsilon");
  ReplayBuffer buffer = filled(8, true, 4);
  Rng rng(1);
  ReplaySample sample;
  REQUIRE_INVALID(sample_replay(buffer, 4, 1.5, rng, sample), "beta");
  REQUIRE_INVALID(sample_replay(buffer, 0, 0.5, rng, sample), "count");
  ReplayBuffer empty = make_replay_buffer(replay_parameters(8, true), 2, 1);
  REQUIRE_INVALID(sample_replay(empty, 4, 0.5, rng, sample), "empty");
  const std::vector<Index> two{0, 1}, outside{0, 7}, one{0};
  Vector<double> td(2);
  td << 1.0, std::nan("");
  REQUIRE_INVALID(update_priorities(buffer, two, td), "td_errors");
  td << 1.0, 2.0;
  REQUIRE_INVALID(update_priorities(buffer, outside, td), "index 7");
  REQUIRE_INVALID(update_priorities(buffer, one, td), "td_errors");
  SumTree tree = make_sum_tree(4);
  REQUIRE_INVALID(set_priority(tree, 0, std::nan("")), "priority");
  REQUIRE_INVALID(set_priority(tree, 0, -1.0), "priority");
  Vector<double> observation(2), action(1);
  observation << 1.0, std::nan("");
  action << 0.0;
  REQUIRE_INVALID(add_transition(buffer, observation, action, 0.0, observation, false), "observation");
}
