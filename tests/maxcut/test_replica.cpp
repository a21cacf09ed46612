// Tests for kspin/maxcut/replica.hpp: the relaxed K-spin minimization of Eq. 15 and its annealing.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::maxcut;

TEST_CASE("the entropy annealing term has the gradient T atanh(x)", "[maxcut][replica]") {
  auto temperature = std::make_shared<double>(0.7);
  const EntropyAnnealingTerm term(temperature);
  Rng rng(3);
  const Vector<double> x = testing::random_vector<double>(6, rng, -0.9, 0.9);
  Vector<double> gradient = Vector<double>::Zero(6);
  term.add_gradient(x, 1.0, gradient);
  const Vector<double> numeric =
      central_difference_gradient([&](const Vector<double>& y) { return term.energy(y); }, x, 1e-6);
  CHECK((gradient - numeric).norm() < 1e-6);
  // -T S at x = 0 is -T n ln 2; at x = +-1 the entropy vanishes.
  CHECK(term.energy(Vector<double>::Zero(6)) == Approx(-0.7 * 6 * std::log(2.0)));
  CHECK(term.energy(Vector<double>::Ones(6)) == Approx(0.0).margin(1e-12));
}

TEST_CASE("a trial rounds K replicas and repeats exactly with the same seed", "[maxcut][replica]") {
  const Graph graph = testing::random_graph(30, 0.2, 2, testing::Weights::unit);
  ReplicaRelaxationParameters p;
  p.replicas = 4;
  p.batch = 2;
  p.steps = 60;
  ReplicaRelaxation a(graph, p), b(graph, p);
  std::vector<Spins> first, second, other;
  const double energy = a.run(17, first);
  CHECK(b.run(17, second) == energy);
  CHECK(first == second);
  a.run(18, other);
  CHECK(other != first);
  REQUIRE(first.size() == 8);  // batch * K
  CHECK(first[0] != first[4]);  // the two trials of the batch start apart
  for (const Spins& spins : first) {
    REQUIRE(spins.size() == 30);
    for (const auto s : spins) REQUIRE((s == 1 || s == -1));
  }
}

TEST_CASE("the relaxed replicas alone cut an even cycle completely", "[maxcut][replica]") {
  // Bipartite: the optimum cuts every edge; minimizing Eq. 15 from a small random start gets it.
  Graph cycle;
  cycle.vertex_count = 12;
  for (Index v = 0; v < 12; ++v) cycle.edges.push_back({v, (v + 1) % 12, 1.0});
  for (const Index k : {1, 3}) {
    ReplicaRelaxationParameters p;
    p.replicas = k;
    ReplicaRelaxation relaxation(cycle, p);
    std::vector<Spins> rounded;
    double best = 0;
    for (std::uint64_t seed = 0; seed < 4; ++seed) {
      relaxation.run(seed, rounded);
      for (const Spins& spins : rounded) best = std::max(best, cut_value(cycle, spins));
    }
    CHECK(best == 12);
  }
}

TEST_CASE("a stop predicate ends the relaxation early and still rounds every replica", "[maxcut][replica]") {
  const Graph graph = testing::random_graph(30, 0.2, 4, testing::Weights::unit);
  ReplicaRelaxationParameters p;
  p.replicas = 3;
  p.batch = 2;
  p.steps = 50;
  ReplicaRelaxation relaxation(graph, p);
  std::vector<Spins> full, stopped;
  int asked = 0;
  relaxation.run(5, full, [&] { return ++asked > 1000; });
  CHECK(asked == 51);  // asked at every point Adam evaluates (50 steps, then the end point)
  asked = 0;
  relaxation.run(5, stopped, [&] { return ++asked >= 3; });
  CHECK(asked == 3);  // stopped after two steps
  REQUIRE(stopped.size() == 6);
  for (const Spins& spins : stopped) {
    REQUIRE(spins.size() == 30);
    for (const auto s : spins) REQUIRE((s == 1 || s == -1));
  }
  std::vector<Spins> again;
  relaxation.run(5, again, [] { return false; });
  CHECK(again == full);  // a predicate that never fires changes nothing
}

TEST_CASE("ReplicaRelaxationParameters::validate names the field", "[maxcut][replica]") {
  ReplicaRelaxationParameters p;
  p.replicas = 0;
  REQUIRE_INVALID(p.validate(), "ReplicaRelaxationParameters", "replicas");
  p = {};
  p.gamma = 1.5;
  REQUIRE_INVALID(p.validate(), "gamma");
  p = {};
  p.steps = 0;
  REQUIRE_INVALID(p.validate(), "steps");
  p = {};
  p.batch = 0;
  REQUIRE_INVALID(p.validate(), "batch");
  p = {};
  p.learning_rate = std::nan("");
  REQUIRE_INVALID(p.validate(), "learning_rate");
  p = {};
  p.initial_spread = 0;
  REQUIRE_INVALID(p.validate(), "initial_spread");
  p = {};
  p.final_temperature = 2;
  REQUIRE_INVALID(p.validate(), "final_temperature");
  p = {};
  p.final_temperature = 0;
  REQUIRE_INVALID(p.validate(), "final_temperature must be > 0");
  p = {};
  p.initial_temperature = -1;
  REQUIRE_INVALID(p.validate(), "initial_temperature");
  REQUIRE_INVALID(ReplicaRelaxation(Graph{4, {}}, p), "initial_temperature");
}
