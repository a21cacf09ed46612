// Tests for kspin/tnco/kspin_order.hpp: the K-spin Hamiltonian of contraction ordering against
// its literal definition on every binary assignment, its gradient against finite differences,
// the exact value at the reference path, decoding (always a valid path, and the inverse of
// encoding), the search's reproducibility, and the parameter checks.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/core/finite_difference.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/kspin_order.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <vector>

using namespace kspin;
using namespace kspin::tnco;

namespace {

KSpinOrderParameters parameters_for(KSpinWeights weights, Index replicas) {
  KSpinOrderParameters p;
  p.weights = weights;
  p.replicas = replicas;
  p.gamma = 0.7;
  p.coupling_strength = 0.8;
  p.step_penalty = 1.5;
  p.coverage_penalty = 1.25;
  p.cost_weight = 0.9;
  p.outer_penalty = 0.6;
  return p;
}

KSpinOrderModel model_for(const Network& network, const KSpinOrderParameters& p) {
  const SsaPath reference = greedy_path(network);
  return p.weights == KSpinWeights::original_graph ? kspin_order_model(network, p) : kspin_order_model(network, p, &reference);
}

// The Hamiltonian from its definition: per replica A (2 - S_j)^2 literally squared, B for every
// tensor in no operand, C w on adjacent pairs and D on the other pairs of a step; the chain as the
// sum over all replica paths of gamma^{K-k} prod w / s, s = max weighted degree / strength.
double literal_energy(const KSpinOrderModel& model, const KSpinOrderParameters& p, const Matrix<double>& x) {
  const Index m = model.spin_count();
  Matrix<double> w = Matrix<double>::Zero(m, m);
  for (const KSpinOrderModel::Pair& pair : model.pairs) w(pair.a, pair.b) = w(pair.b, pair.a) = pair.weight;
  const double degree = w.rowwise().sum().maxCoeff();
  const double s = degree > 0 ? degree / p.coupling_strength : 1.0;
  double total = 0;
  for (Index k = 0; k < x.cols(); ++k) {
    for (Index j = 0; j < model.step_count(); ++j) {
      const Index begin = model.step_offset[static_cast<std::size_t>(j)], end = model.step_offset[static_cast<std::size_t>(j) + 1];
      double sum = 0;
      for (Index a = begin; a < end; ++a) sum += x(a, k);
      total += p.step_penalty * (2 - sum) * (2 - sum);
      for (Index a = begin; a < end; ++a)
        for (Index b = a + 1; b < end; ++b)
          total += (w(a, b) > 0 ? p.cost_weight * w(a, b) : p.outer_penalty) * x(a, k) * x(b, k);
    }
    for (const std::vector<Index>& spins : model.coverage) {
      bool covered = false;
      for (const Index spin : spins) covered = covered || x(spin, k) == 1;
      if (!covered) total += p.coverage_penalty;
    }
  }
  const Index replicas = x.cols();
  for (Index last = 1; last < replicas; ++last) {  // paths over replicas 0..last
    const double coefficient = std::pow(p.gamma, static_cast<double>(replicas - 1 - last));
    kspin::testing::for_each_path(m, last, [&](const std::vector<Index>& path) {
      double term = coefficient * x(path[0], 0);
      for (std::size_t r = 1; r < path.size(); ++r) term *= w(path[r - 1], path[r]) / s * x(path[r], static_cast<Index>(r));
      total += term;
    });
  }
  return total;
}

// A random network with, on top of random_network's edges and open legs, `hyperedges` indices
// shared by three tensors each.
Network hyper_network(Rng& rng, Index tensors, Index extra, Index open_legs, Index hyperedges) {
  Network network = test::random_network(rng, tensors, extra, 3, open_legs);
  for (Index h = 0; h < hyperedges && tensors >= 3; ++h) {
    std::vector<Index> chosen;
    while (chosen.size() < 3) {
      const Index t = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(tensors)));
      if (std::find(chosen.begin(), chosen.end(), t) == chosen.end()) chosen.push_back(t);
    }
    const Index id = network.index_count();
    network.dimensions.push_back(2);
    for (const Index t : chosen) network.tensors[static_cast<std::size_t>(t)].push_back(id);
  }
  return network;
}

// Two networks side by side (no shared index): a disconnected network.
Network disjoint_union(const Network& a, const Network& b) {
  Network out = a;
  const Index shift = a.index_count();
  for (const std::vector<Index>& tensor : b.tensors) {
    std::vector<Index> moved;
    for (const Index i : tensor) moved.push_back(i + shift);
    out.tensors.push_back(moved);
  }
  out.dimensions.insert(out.dimensions.end(), b.dimensions.begin(), b.dimensions.end());
  for (const Index i : b.output) out.output.push_back(i + shift);
  return out;
}

bool same_steps(const SsaPath& a, const SsaPath& b) {
  if (a.steps.size() != b.steps.size()) return false;
  for (std::size_t t = 0; t < a.steps.size(); ++t) {
    if (std::min(a.steps[t][0], a.steps[t][1]) != std::min(b.steps[t][0], b.steps[t][1])) return false;
    if (std::max(a.steps[t][0], a.steps[t][1]) != std::max(b.steps[t][0], b.steps[t][1])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("kspin order: the engine's energy is the literal Hamiltonian on every binary assignment", "[tnco][kspin]") {
  Rng rng(11);
  for (const KSpinWeights weights : {KSpinWeights::original_graph, KSpinWeights::reference_path}) {
    for (const Index n : {Index{3}, Index{4}}) {
      const Network network = test::random_network(rng, n, 1, 4, 1);
      const Index replicas = n == 3 ? 2 : 1;
      const KSpinOrderParameters p = parameters_for(weights, replicas);
      const KSpinOrderModel model = model_for(network, p);
      CHECK(model.spin_count() == (weights == KSpinWeights::original_graph ? n * (n - 1) : n * (n + 1) / 2 - 1));
      auto temperature = std::make_shared<double>(0.0);
      const auto hamiltonian = kspin_order_hamiltonian(model, p, temperature);
      const Index m = model.spin_count();
      const Index bits = m * replicas;
      REQUIRE(bits <= 16);
      Matrix<double> x(m, replicas);
      for (std::uint64_t code = 0; code < (std::uint64_t{1} << bits); ++code) {
        for (Index b = 0; b < bits; ++b) x(b % m, b / m) = static_cast<double>((code >> b) & 1u);
        const double expected = literal_energy(model, p, x);
        const double got = energy(hamiltonian, x);
        if (std::abs(got - expected) > 1e-9 * (1 + std::abs(expected))) {
          FAIL_CHECK("weights " << to_string(weights) << " n " << n << " code " << code << ": engine " << got
                                << " literal " << expected);
          break;
        }
      }
    }
  }
}

TEST_CASE("kspin order: original-graph weights are each adjacent pair's cost, from the network itself", "[tnco][kspin]") {
  // Every step j has the N original tensors as spins j N + u; a pair (u, v) of tensors that share
  // an index is a pair of every step, its log2 cost l = the log2 size of the union of their
  // indices, its weight l / max l (log2_flops) or 2^(l - max l) (relative_flops); no other pairs.
  Rng rng(21);
  for (int trial = 0; trial < 6; ++trial) {
    const Network network = hyper_network(rng, 4 + trial % 3, 2, trial % 2, trial % 2);
    const Index n = network.tensor_count();
    std::map<std::pair<Index, Index>, double> log2_cost;
    for (Index u = 0; u < n; ++u)
      for (Index v = u + 1; v < n; ++v) {
        std::vector<Index> a = network.tensors[static_cast<std::size_t>(u)], b = network.tensors[static_cast<std::size_t>(v)];
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        std::vector<Index> shared, joined;
        std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
        if (shared.empty()) continue;
        std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(joined));
        double l = 0;
        for (const Index i : joined) l += std::log2(static_cast<double>(network.dimensions[static_cast<std::size_t>(i)]));
        log2_cost[{u, v}] = l;
      }
    REQUIRE_FALSE(log2_cost.empty());
    double top = 0;
    for (const auto& [pair, l] : log2_cost) top = std::max(top, l);
    for (const KSpinCostScale scale : {KSpinCostScale::log2_flops, KSpinCostScale::relative_flops}) {
      KSpinOrderParameters p;
      p.cost_scale = scale;
      const KSpinOrderModel model = kspin_order_model(network, p);
      REQUIRE(model.step_count() == n - 1);
      CHECK(model.pairs.size() == log2_cost.size() * static_cast<std::size_t>(n - 1));
      for (const KSpinOrderModel::Pair& pair : model.pairs) {
        const Index step = pair.a / n, u = pair.a % n, v = pair.b % n;
        CHECK(pair.b / n == step);
        const auto found = log2_cost.find({u, v});
        REQUIRE(found != log2_cost.end());
        const double expected = scale == KSpinCostScale::log2_flops ? found->second / top : std::exp2(found->second - top);
        CHECK(pair.weight == Approx(expected).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("kspin order: three replicas match the literal chain at random binary points", "[tnco][kspin]") {
  Rng rng(12);
  for (const KSpinWeights weights : {KSpinWeights::original_graph, KSpinWeights::reference_path}) {
    const Network network = test::random_network(rng, 4, 2, 3);
    const KSpinOrderParameters p = parameters_for(weights, 3);
    const KSpinOrderModel model = model_for(network, p);
    const auto hamiltonian = kspin_order_hamiltonian(model, p, std::make_shared<double>(0.0));
    for (int trial = 0; trial < 20; ++trial) {
      Matrix<double> x(model.spin_count(), 3);
      for (Index i = 0; i < x.size(); ++i) x(i) = rng.bernoulli(0.4) ? 1.0 : 0.0;
      CHECK(energy(hamiltonian, x) == Approx(literal_energy(model, p, x)).epsilon(1e-10).margin(1e-10));
    }
  }
}

TEST_CASE("kspin order: the gradient matches finite differences, in spins and in theta", "[tnco][kspin]") {
  Rng rng(13);
  for (const KSpinWeights weights : {KSpinWeights::original_graph, KSpinWeights::reference_path}) {
    const Network network = hyper_network(rng, 6, 3, 2, 1);
    const KSpinOrderParameters p = parameters_for(weights, 3);
    const KSpinOrderModel model = model_for(network, p);
    auto temperature = std::make_shared<double>(0.3);
    const auto hamiltonian = kspin_order_hamiltonian(model, p, temperature);
    Matrix<double> x(model.spin_count(), 3);
    for (Index i = 0; i < x.size(); ++i) x(i) = uniform(rng, 0.05, 0.95);
    const Matrix<double> analytic = gradient(hamiltonian, x);
    const Matrix<double> numeric =
        central_difference_gradient([&](const Matrix<double>& point) { return energy(hamiltonian, point); }, x, 1e-6);
    CHECK((analytic - numeric).cwiseAbs().maxCoeff() <= 1e-6 * (1 + numeric.cwiseAbs().maxCoeff()));

    auto problem = make_problem(hamiltonian, LogisticBinary{});
    Matrix<double> theta(model.spin_count(), 3);
    for (Index i = 0; i < theta.size(); ++i) theta(i) = uniform(rng, -1.5, 1.5);
    Matrix<double> g(theta.rows(), theta.cols());
    problem.evaluate_with_gradient(theta, g);
    const Matrix<double> g_numeric =
        central_difference_gradient([&](const Matrix<double>& point) { return problem.evaluate(point); }, theta, 1e-6);
    CHECK((g - g_numeric).cwiseAbs().maxCoeff() <= 1e-6 * (1 + g_numeric.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("kspin order: at the reference path the energy is its flops and decoding gives it back", "[tnco][kspin]") {
  Rng rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 4 + static_cast<Index>(uniform_index(rng, 6));
    const Network network = test::random_network(rng, n, static_cast<Index>(uniform_index(rng, 5)), 5,
                                                 static_cast<Index>(uniform_index(rng, 3)));
    KSpinOrderParameters p = parameters_for(KSpinWeights::reference_path, 1);
    p.cost_scale = KSpinCostScale::relative_flops;
    const SsaPath reference = random_greedy(network, {}, Budget{10, 1 + trial % 3, 1, 7}, Objective::flops).path;
    const KSpinOrderModel model = kspin_order_model(network, p, &reference);
    const Vector<double> x = kspin_encode_path(network, model, reference);
    CHECK(x.sum() == Approx(2.0 * static_cast<double>(n - 1)));
    const auto hamiltonian = kspin_order_hamiltonian(model, p, std::make_shared<double>(0.0));
    const double flops = std::exp2(contraction_cost(network, reference).flops.log2());
    CHECK(energy(hamiltonian, Matrix<double>(x)) ==
          Approx(p.cost_weight * flops / std::exp2(model.log2_scale)).epsilon(1e-9));
    CHECK(same_steps(kspin_decode(network, model, x), reference));
  }
}

TEST_CASE("kspin order: original-graph decoding inverts encoding for every connected path", "[tnco][kspin]") {
  Rng rng(15);
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 3 + static_cast<Index>(uniform_index(rng, 8));
    const Network network = hyper_network(rng, n, 2, 1, trial % 2);
    const KSpinOrderParameters p = parameters_for(KSpinWeights::original_graph, 2);
    const KSpinOrderModel model = kspin_order_model(network, p);
    GreedyParameters noisy;
    noisy.temperature = 1.0;
    noisy.costmod = 0.5;
    Rng noise(static_cast<std::uint64_t>(trial));
    const SsaPath path = greedy_path(network, noisy, noise);
    CHECK(same_steps(kspin_decode(network, model, kspin_encode_path(network, model, path)), path));
  }
}

TEST_CASE("kspin order: every decoded assignment is a valid path (hyperedges, open legs, disconnected)", "[tnco][kspin]") {
  Rng rng(16);
  for (int trial = 0; trial < 60; ++trial) {
    const Index n = 2 + static_cast<Index>(uniform_index(rng, 13));
    Network network = hyper_network(rng, n, static_cast<Index>(uniform_index(rng, 6)),
                                    static_cast<Index>(uniform_index(rng, 3)), static_cast<Index>(uniform_index(rng, 3)));
    if (trial % 4 == 3) network = disjoint_union(network, test::random_network(rng, 3, 1, 3, 1));
    for (const KSpinWeights weights : {KSpinWeights::original_graph, KSpinWeights::reference_path}) {
      const KSpinOrderModel model = model_for(network, parameters_for(weights, 1));
      const Index m = model.spin_count();
      std::vector<Vector<double>> inputs = {Vector<double>::Zero(m), Vector<double>::Ones(m), Vector<double>::Constant(m, 0.5)};
      for (int r = 0; r < 4; ++r) {
        Vector<double> x(m);
        for (Index i = 0; i < m; ++i) x[i] = r % 2 ? (rng.bernoulli(0.3) ? 1.0 : 0.0) : uniform01(rng);
        inputs.push_back(x);
      }
      for (const Vector<double>& x : inputs) {
        const SsaPath path = kspin_decode(network, model, x);
        CHECK_NOTHROW(validate_ssa_path(network.tensor_count(), path));
      }
    }
  }
}

TEST_CASE("kspin order: the search is valid, seeded, and the same on 1 or 2 threads", "[tnco][kspin]") {
  Rng rng(17);
  for (const int variant : {0, 1, 2}) {
    const Network network = hyper_network(rng, 9, 4, 2, 1);
    KSpinOrderParameters p;
    p.weights = variant == 0 ? KSpinWeights::original_graph : KSpinWeights::reference_path;
    p.warm_start = variant == 2;
    p.steps = 40;
    p.rounds = 2;
    Budget budget;
    budget.time_limit_s = std::numeric_limits<double>::infinity();
    budget.trial_limit = 3;
    budget.seed = 5;
    const SearchResult one = kspin_order_search(network, p, budget, Objective::flops);
    const SearchResult again = kspin_order_search(network, p, budget, Objective::flops);
    budget.threads = 2;
    const SearchResult two = kspin_order_search(network, p, budget, Objective::flops);
    CHECK_NOTHROW(validate_ssa_path(network.tensor_count(), one.path));
    CHECK(one.trials == 3);
    CHECK(one.status == Status::iteration_limit);
    CHECK(one.cost.flops == contraction_cost(network, one.path).flops);
    CHECK(same_steps(one.path, again.path));
    CHECK(same_steps(one.path, two.path));
    CHECK(one.best_trial == two.best_trial);
  }
  Network single;
  single.tensors = {{0}};
  single.dimensions = {3};
  CHECK(kspin_order_search(single, {}, Budget{1, 1}, Objective::flops).path.steps.empty());
}

TEST_CASE("kspin order: Adam takes the Hamiltonian far below random binary spins", "[tnco][kspin]") {
  // A relaxation that did not minimize would end near its start; here the rounded end of every
  // run must lie below half the best energy of 64 binary draws with the start's per-step density.
  // (On 6 tensors the decoded paths are not better than decoding random spins: the optimizer
  // works, the formulation's minimum is not the cheapest path.)
  Rng rng(2024);
  for (int run = 0; run < 4; ++run) {
    const Network network = test::random_network(rng, 6, 3, 4);
    const KSpinOrderParameters p;
    const KSpinOrderModel model = kspin_order_model(network, p);
    auto temperature = std::make_shared<double>(0.0);
    const auto hamiltonian = kspin_order_hamiltonian(model, p, temperature);
    Rng start(static_cast<std::uint64_t>(run));
    const KSpinRelaxation relaxed = kspin_relax(network, model, p, start, [] { return false; });
    const Index m = model.spin_count(), replicas = p.replicas;
    const Matrix<double> rounded = (relaxed.spins.array() > 0.5).cast<double>().matrix();
    double best_random = std::numeric_limits<double>::infinity();
    Rng noise(99);
    for (int draw = 0; draw < 64; ++draw) {
      Matrix<double> x(m, replicas);
      for (Index j = 0; j < model.step_count(); ++j) {
        const Index begin = model.step_offset[static_cast<std::size_t>(j)];
        const Index count = model.step_offset[static_cast<std::size_t>(j) + 1] - begin;
        const double density = std::clamp(2.0 / static_cast<double>(count), 0.02, 0.75);
        for (Index s = begin; s < begin + count; ++s)
          for (Index k = 0; k < replicas; ++k) x(s, k) = uniform01(noise) < density ? 1.0 : 0.0;
      }
      best_random = std::min(best_random, energy(hamiltonian, x));
    }
    INFO("run " << run << ": rounded " << energy(hamiltonian, rounded) << ", best random " << best_random);
    CHECK(energy(hamiltonian, rounded) < 0.5 * best_random);
  }
}

TEST_CASE("kspin order: bad parameters and inputs are rejected, naming the field", "[tnco][kspin]") {
  auto rejects = [](auto change, const char* field) {
    KSpinOrderParameters p;
    change(p);
    REQUIRE_INVALID(p.validate(), "KSpinOrderParameters", field);
  };
  rejects([](KSpinOrderParameters& p) { p.replicas = 0; }, "replicas");
  rejects([](KSpinOrderParameters& p) { p.gamma = 0; }, "gamma");
  rejects([](KSpinOrderParameters& p) { p.gamma = 1.5; }, "gamma");
  rejects([](KSpinOrderParameters& p) { p.coupling_strength = 0; }, "coupling_strength");
  rejects([](KSpinOrderParameters& p) { p.step_penalty = -1; }, "step_penalty");
  rejects([](KSpinOrderParameters& p) { p.coverage_penalty = NAN; }, "coverage_penalty");
  rejects([](KSpinOrderParameters& p) { p.cost_weight = -0.5; }, "cost_weight");
  rejects([](KSpinOrderParameters& p) { p.outer_penalty = INFINITY; }, "outer_penalty");
  rejects([](KSpinOrderParameters& p) { p.steps = 0; }, "steps");
  rejects([](KSpinOrderParameters& p) { p.learning_rate = 0; }, "learning_rate");
  rejects([](KSpinOrderParameters& p) { p.initial_spread = -1; }, "initial_spread");
  rejects([](KSpinOrderParameters& p) { p.initial_temperature = -1; }, "initial_temperature");
  rejects([](KSpinOrderParameters& p) { p.final_temperature = 1; }, "final_temperature");
  rejects([](KSpinOrderParameters& p) { p.final_temperature = 0; }, "final_temperature");
  rejects([](KSpinOrderParameters& p) { p.rounds = 0; }, "rounds");
  rejects([](KSpinOrderParameters& p) { p.max_tensors = 1; }, "max_tensors");

  Rng rng(18);
  const Network network = test::random_network(rng, 5, 1, 3);
  KSpinOrderParameters p;
  p.weights = KSpinWeights::reference_path;
  REQUIRE_INVALID(kspin_order_model(network, p), "kspin_order_model", "reference");
  p.max_tensors = 4;
  REQUIRE_INVALID(kspin_order_search(network, p, Budget{1, 1}, Objective::flops), "max_tensors");
  p.max_tensors = 100;
  SsaPath short_path;
  REQUIRE_INVALID(kspin_order_model(network, p, &short_path), "reference");
  const SsaPath reference = greedy_path(network);
  const KSpinOrderModel model = kspin_order_model(network, p, &reference);
  REQUIRE_INVALID(kspin_decode(network, model, Vector<double>::Zero(3)), "kspin_decode", "entries");
}
