// Tests for kspin/maxcut/replica.hpp: the relaxed K-spin minimization of Eq. 15 and its annealing.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::maxcut;

TEST_CASE("a trial rounds K replicas and repeats exactly with the same seed", "[maxcut][replica]") {
  const Graph graph = testing::random_graph(30, 0.2, 2, testing::Weights::unit);
  ReplicaRelaxationParameters p;
  p.replicas = 4;
  p.batch = 2;
  p.steps = 60;
  ReplicaRelaxation a(graph, p), b(graph, p);
  std::vector<Spins> first, second, other;
  const RelaxationOutcome outcome = a.run(17, first);
  CHECK(outcome.status == Status::iteration_limit);
  CHECK(outcome.steps == 60);
  CHECK(b.run(17, second).energy == outcome.energy);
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
  const RelaxationOutcome whole = relaxation.run(5, full, [&] { return ++asked > 1000; });
  CHECK(asked == 51);  // asked at every point Adam evaluates (50 steps, then the end point)
  CHECK(whole.status == Status::iteration_limit);
  CHECK(whole.steps == 50);
  asked = 0;
  const RelaxationOutcome cut_short = relaxation.run(5, stopped, [&] { return ++asked >= 3; });
  CHECK(asked == 3);  // stopped after two steps
  CHECK(cut_short.status == Status::stopped_by_callback);
  CHECK(cut_short.steps == 2);
  REQUIRE(stopped.size() == 6);
  for (const Spins& spins : stopped) {
    REQUIRE(spins.size() == 30);
    for (const auto s : spins) REQUIRE((s == 1 || s == -1));
  }
  std::vector<Spins> again;
  relaxation.run(5, again, [] { return false; });
  CHECK(again == full);  // a predicate that never fires changes nothing
}

TEST_CASE("the construction's spectral radius watches a deadline, and without one is the union's", "[maxcut][replica]") {
  const Graph graph = testing::random_graph(60, 0.3, 4, testing::Weights::small_integers);
  ReplicaRelaxationParameters parameters;
  parameters.batch = 3;
  const ReplicaRelaxation relaxation(graph, parameters);
  CHECK(relaxation.spectral_scale().status != Status::stopped_by_callback);
  // The power iteration on the batch's disjoint union, as GraphReplicaTensor computes it.
  std::vector<WeightedEdge> edges;
  for (Index b = 0; b < 3; ++b)
    for (const WeightedEdge& e : graph.edges) edges.push_back({b * 60 + e.u, b * 60 + e.v, e.weight});
  const SparseTransfer<double> union_adjacency(symmetric_adjacency<double>(180, edges));
  const auto expected = spectral_radius_estimate(union_adjacency);
  CHECK(relaxation.spectral_scale().value == expected.value);
  CHECK(relaxation.spectral_scale().iterations == expected.iterations);
  // A deadline that passes at the second question: two products, then a trial as usual.
  int asked = 0;
  ReplicaRelaxation hurried(graph, parameters, [&] { return ++asked >= 2; });
  CHECK(hurried.spectral_scale().status == Status::stopped_by_callback);
  CHECK(hurried.spectral_scale().iterations == 2);
  CHECK(hurried.spectral_scale().value > 0);
  CHECK(hurried.spectral_scale().value <= expected.value * (1 + 1e-12));
  std::vector<Spins> rounded;
  const RelaxationOutcome outcome = hurried.run(5, rounded);
  CHECK(outcome.status == Status::iteration_limit);
  CHECK(rounded.size() == 3 * 8);
  for (const Spins& spins : rounded) CHECK(spins.size() == 60);
  // Without normalization there is no estimate.
  parameters.normalization = CouplingNormalization::none;
  CHECK(ReplicaRelaxation(graph, parameters).spectral_scale().iterations == 0);
  // A graph whose weights are all zero is refused by name, as before.
  Graph zeros;
  zeros.vertex_count = 3;
  zeros.edges = {{0, 1, 0.0}};
  REQUIRE_INVALID(ReplicaRelaxation(zeros, ReplicaRelaxationParameters{}), "the graph has no edges (or zero weights)");
}

TEST_CASE("the replica Hamiltonian is sum_k H(x^k) plus the literal coupling J of Eq. 15", "[maxcut][replica]") {
  // E_K(X) - sum_k E_1(x^k) must be the coupling alone: sum over paths of k + 1 = 2..K spins that
  // start at the first replica of gamma^{K-1-k} w(j0,j1)...w(j_{k-1},j_k) x^0_{j0}...x^k_{jk}.
  // Without the coupling (or with a wrong gamma power) the difference would be 0 (or another sum).
  const Graph graph = testing::random_graph(7, 0.5, 12, testing::Weights::small_integers);
  REQUIRE(graph.edges.size() >= 5);
  ReplicaRelaxationParameters p;
  p.batch = 1;
  p.gamma = 0.7;
  p.normalization = CouplingNormalization::none;  // J with the literal weights
  const auto hamiltonian = maxcut::detail::replica_hamiltonian(graph, p, std::make_shared<double>(0.0));
  Matrix<double> w = Matrix<double>::Zero(7, 7);
  for (const WeightedEdge& e : graph.edges) w(e.u, e.v) = w(e.v, e.u) = e.weight;
  Rng rng(8);
  const Index replicas = 4;
  const Matrix<double> x = testing::random_matrix<double>(7, replicas, rng, -0.9, 0.9);
  double uncoupled = 0;
  for (Index k = 0; k < replicas; ++k) uncoupled += energy(hamiltonian, x.col(k));
  testing::LiteralSum<double> coupling;
  for (Index k = 1; k < replicas; ++k)
    testing::for_each_path(7, k, [&](const std::vector<Index>& path) {
      double term = std::pow(p.gamma, static_cast<double>(replicas - 1 - k));
      for (std::size_t m = 0; m + 1 < path.size(); ++m) term *= w(path[m], path[m + 1]);
      for (std::size_t m = 0; m < path.size(); ++m) term *= x(path[m], static_cast<Index>(m));
      coupling.add(term);
    });
  REQUIRE(std::abs(coupling.value) > 0.1);  // the test data has a coupling to see
  CHECK(energy(hamiltonian, x) - uncoupled == Approx(coupling.value).margin(1e-12 * coupling.magnitude + 1e-12));
}

TEST_CASE("coupled replicas move differently from one replica, uncoupled copies identically", "[maxcut][replica]") {
  const Graph graph = testing::random_graph(24, 0.25, 9, testing::Weights::small_integers);
  const Index n = graph.vertex_count;
  ReplicaRelaxationParameters p;
  p.steps = 40;
  p.batch = 1;
  p.replicas = 1;
  ReplicaRelaxation single(graph, p);
  p.replicas = 4;
  ReplicaRelaxation coupled(graph, p);
  p.replicas = 1;
  p.batch = 2;
  ReplicaRelaxation two_copies(graph, p);  // two trials in one call: block-diagonal, no coupling
  std::vector<Spins> rounded;
  // Stopped before the first step, theta is the start: it is drawn column by column, so
  // replica 0 of K = 4 and copy 0 of the batch start exactly where the single replica starts.
  const auto at_once = [] { return true; };
  single.run(3, rounded, at_once);
  coupled.run(3, rounded, at_once);
  two_copies.run(3, rounded, at_once);
  REQUIRE(coupled.theta().col(0) == single.theta());
  REQUIRE(two_copies.theta().topRows(n) == single.theta());
  single.run(3, rounded);
  coupled.run(3, rounded);
  two_copies.run(3, rounded);
  // Adam acts coordinate by coordinate and the local terms column by column, so only the coupling
  // J can make replica 0 of K = 4 leave the single replica's path ...
  const double coupled_gap = (coupled.theta().col(0) - single.theta()).cwiseAbs().maxCoeff();
  // ... while an uncoupled copy follows it to the last bit.
  CHECK(two_copies.theta().topRows(n) == single.theta());
  // Without coupling the gap is exactly 0 (the copies above); any bound > 0 tells coupled from
  // uncoupled. 0.1 is one Adam step (learning_rate 0.1); measured: 3.8 with gamma 0.9 after 40
  // steps (0.05 after 5, 3e-9 after 1: the first Adam step is about lr * sign(gradient) either way).
  INFO("max |theta_K4^0 - theta_K1| = " << coupled_gap);
  CHECK(coupled_gap > 0.1);
  // On this graph the coupling also changes replica 0's rounded partition (measured, deterministic).
  single.run(3, rounded);
  const Spins alone = rounded[0];
  coupled.run(3, rounded);
  CHECK(rounded[0] != alone);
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
