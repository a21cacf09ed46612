// kspin_bench: microbenchmarks of the core engine (Google Benchmark). Keep the names: results
// are compared over time (bench/README.md).
//
//   replica_energy_gradient/<N>/<K>   energy + gradient of the Eq. 15 replica Hamiltonian (graph
//                                     coupling + per-replica Ising energy) on a random graph of
//                                     average degree 6
//   replica_chain_energy_gradient/<N>/<K>   the same without the local terms (coupling only)
//   spmv_reference/<N>/<K>            2K Eigen sparse matrix-vector products with the same matrix
//   segment_estimator_fast/<K>        Eq. 5 by reward-to-go, N' = 1000 segments, d = 64, each score
//                                     grad log pi computed when needed (N' K evaluations)
//   segment_estimator_literal/<K>     Eq. 5 as written, nested sum over j <= k (N' K (K+1)/2)
//   segment_estimator_*_stored/<K>    the same two with all scores precomputed in a matrix
#include <kspin/core/core.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace {

using kspin::Index;
using kspin::Matrix;

// A random simple graph with about 3N edges (average degree 6), the same for a given N.
const std::vector<kspin::WeightedEdge>& random_graph(Index n) {
  static std::map<Index, std::vector<kspin::WeightedEdge>> cache;
  auto found = cache.find(n);
  if (found != cache.end()) return found->second;
  kspin::Rng rng(static_cast<std::uint64_t>(n));
  auto vertex = [n](kspin::Rng& r) { return static_cast<Index>(r.uniform_index(static_cast<std::uint64_t>(n))); };
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(static_cast<std::size_t>(3 * n));
  for (Index e = 0; e < 3 * n; ++e) {
    const Index u = vertex(rng), v = vertex(rng);
    if (u != v) pairs.emplace_back(std::min(u, v), std::max(u, v));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<kspin::WeightedEdge> edges;
  edges.reserve(pairs.size());
  for (const auto& [u, v] : pairs) edges.push_back({u, v, 1.0});
  return cache.emplace(n, std::move(edges)).first->second;
}

using Tensor = kspin::GraphReplicaTensor<kspin::SparseTransfer<double>>;

const Tensor& replica_tensor(Index n) {
  static std::map<Index, std::unique_ptr<Tensor>> cache;
  auto found = cache.find(n);
  if (found != cache.end()) return *found->second;
  kspin::GraphCouplingParameters parameters;
  parameters.gamma = 0.9;
  parameters.normalization = kspin::CouplingNormalization::max_degree;
  auto tensor = std::make_unique<Tensor>(kspin::graph_replica_tensor(n, random_graph(n), parameters));
  return *cache.emplace(n, std::move(tensor)).first->second;
}

Matrix<double> relaxed_spins(Index n, Index replicas) {
  kspin::Rng rng(7);
  Matrix<double> spins(n, replicas);
  for (Index i = 0; i < spins.size(); ++i) spins(i) = kspin::uniform(rng, -1.0, 1.0);
  return spins;
}

void set_graph_counters(benchmark::State& state, Index n) {
  state.counters["N"] = static_cast<double>(n);
  state.counters["nnz"] = static_cast<double>(replica_tensor(n).adjacency().matrix().nonZeros());
}

template <class H> void time_energy_gradient(benchmark::State& state, const H& hamiltonian) {
  const Index n = state.range(0), replicas = state.range(1);
  const Matrix<double> spins = relaxed_spins(n, replicas);
  Matrix<double> gradient(n, replicas);
  kspin::ChainWorkspace<double> work;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kspin::energy_with_gradient(hamiltonian, spins, gradient, work));
    benchmark::ClobberMemory();
  }
  set_graph_counters(state, n);
}

void replica_energy_gradient(benchmark::State& state) {
  const Tensor& tensor = replica_tensor(state.range(0));
  time_energy_gradient(state, kspin::make_hamiltonian(tensor, kspin::IsingQuadratic<double>(tensor.adjacency())));
}

void replica_chain_energy_gradient(benchmark::State& state) {
  time_energy_gradient(state, kspin::make_hamiltonian(replica_tensor(state.range(0))));
}

void spmv_reference(benchmark::State& state) {
  const Index n = state.range(0), replicas = state.range(1);
  const kspin::SparseMatrix<double>& matrix = replica_tensor(n).adjacency().matrix();
  kspin::Vector<double> x = relaxed_spins(n, 1).col(0);
  kspin::Vector<double> y(n);
  for (auto _ : state) {
    for (Index product = 0; product < 2 * replicas; ++product) {
      y.noalias() = matrix * x;
      x.swap(y);
    }
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_graph_counters(state, n);
}

// N' = 1000 segments of K steps of a linear softmax policy pi(a|s) = softmax(theta phi(s))_a with
// 16 state features and 4 actions, so theta and each score have d = 64 entries. The score of a
// step is computed from its stored (phi, a): grad_theta log pi(a|s) = (e_a - pi(.|s)) phi^T.
struct SegmentData {
  static constexpr Index features = 16, actions = 4, dimension = features * actions;
  Matrix<double> rewards;   // K x N'
  Matrix<double> phi;       // 16 x (K N'), column i*K + j = phi(s^i_j)
  std::vector<int> action;  // K N'
  Matrix<double> theta;     // 4 x 16
  Matrix<double> scores;    // 64 x (K N'), the same scores precomputed (the *_stored benchmarks)

  void score(Index segment, Index step, kspin::VectorRef<double> out) const {
    const Index column = segment * rewards.rows() + step;
    Eigen::Matrix<double, actions, 1> logits = theta * phi.col(column);
    logits = (logits.array() - logits.maxCoeff()).exp().matrix();
    logits /= logits.sum();
    logits[action[static_cast<std::size_t>(column)]] -= 1.0;  // pi - e_a
    Eigen::Map<Eigen::Matrix<double, actions, features>> gradient(out.data());
    gradient.noalias() = -logits * phi.col(column).transpose();
  }
};

SegmentData segment_data(Index steps) {
  const Index segments = 1000;
  kspin::Rng rng(static_cast<std::uint64_t>(steps));
  auto normal = [](kspin::Rng& r) { return kspin::standard_normal(r); };
  auto pick = [](kspin::Rng& r) { return static_cast<int>(r.uniform_index(SegmentData::actions)); };
  SegmentData data;
  data.rewards.resize(steps, segments);
  data.phi.resize(SegmentData::features, steps * segments);
  data.theta.resize(SegmentData::actions, SegmentData::features);
  for (Index i = 0; i < data.rewards.size(); ++i) data.rewards(i) = normal(rng);
  for (Index i = 0; i < data.phi.size(); ++i) data.phi(i) = normal(rng);
  for (Index i = 0; i < data.theta.size(); ++i) data.theta(i) = 0.3 * normal(rng);
  data.action.resize(static_cast<std::size_t>(steps * segments));
  for (int& a : data.action) a = pick(rng);
  data.scores.resize(SegmentData::dimension, steps * segments);
  for (Index c = 0; c < data.scores.cols(); ++c) data.score(c / steps, c % steps, data.scores.col(c));
  return data;
}

template <class Estimate> void time_estimator(benchmark::State& state, Estimate&& estimate) {
  const SegmentData data = segment_data(state.range(0));
  for (auto _ : state) {
    kspin::Vector<double> gradient = estimate(data);
    benchmark::DoNotOptimize(gradient.data());
  }
  state.SetItemsProcessed(state.iterations() * data.rewards.cols());
}

auto computed_scores(const SegmentData& data) {
  return [&data](Index i, Index j, kspin::VectorRef<double> out) { data.score(i, j, out); };
}

void segment_estimator_fast(benchmark::State& state) {
  time_estimator(state, [](const SegmentData& d) {
    return kspin::hamiltonian_policy_gradient(d.rewards, computed_scores(d), SegmentData::dimension, 0.99);
  });
}

void segment_estimator_literal(benchmark::State& state) {
  time_estimator(state, [](const SegmentData& d) {
    return kspin::hamiltonian_policy_gradient_literal(d.rewards, computed_scores(d), SegmentData::dimension, 0.99);
  });
}

void segment_estimator_fast_stored(benchmark::State& state) {
  time_estimator(state, [](const SegmentData& d) { return kspin::hamiltonian_policy_gradient(d.rewards, d.scores, 0.99); });
}

void segment_estimator_literal_stored(benchmark::State& state) {
  time_estimator(state,
                 [](const SegmentData& d) { return kspin::hamiltonian_policy_gradient_literal(d.rewards, d.scores, 0.99); });
}

void graph_sizes(benchmark::internal::Benchmark* b) {
  for (Index n : {10000, 100000, 1000000})
    for (Index k : {2, 8, 16}) b->Args({n, k});
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK(replica_energy_gradient)->Apply(graph_sizes);
BENCHMARK(replica_chain_energy_gradient)->Apply(graph_sizes);
BENCHMARK(spmv_reference)->Apply(graph_sizes);
void segment_lengths(benchmark::internal::Benchmark* b) {
  for (Index k : {4, 8, 16, 32}) b->Arg(k);
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(segment_estimator_fast)->Apply(segment_lengths);
BENCHMARK(segment_estimator_literal)->Apply(segment_lengths);
BENCHMARK(segment_estimator_fast_stored)->Apply(segment_lengths);
BENCHMARK(segment_estimator_literal_stored)->Apply(segment_lengths);

BENCHMARK_MAIN();
