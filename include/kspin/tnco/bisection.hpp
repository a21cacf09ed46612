// kspin/tnco/bisection.hpp - a balanced min-cut bisection of a weighted graph: K relaxed spin
// replicas on the engine, each rounded, made feasible and polished by Fiduccia-Mattheyses.
//
// The vertices are tensors and the edges their shared indices, weighted by log2 of the
// dimension (partition.hpp builds that graph). The bisection is solved as the Ising problem
//     min  -1/2 sum_ij w_ij x_i x_j  +  beta [(sum_i x_i)^2 - sum_i x_i^2]
// (the cut up to a constant, plus a balance term) with K relaxed replicas: x = tanh(theta), the
// replica coupling of Eq. 22 on the negated weights, entropy annealing, Adam (App. E). Each
// replica is rounded, made feasible (each side at most (1 + imbalance) / 2 of the vertices) and
// polished by Fiduccia-Mattheyses passes, which move one vertex at a time under the balance
// bound. Random balanced starts replace the replicas when kspin_replicas = 0 (the ablation).
#pragma once

#include "kspin/core/domains.hpp"
#include "kspin/core/entropy.hpp"
#include "kspin/core/graph.hpp"
#include "kspin/core/hamiltonian.hpp"
#include "kspin/core/local_terms.hpp"
#include "kspin/core/optimize.hpp"
#include "kspin/core/problem.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/schedule.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/tnco/common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <queue>
#include <tuple>
#include <vector>

namespace kspin::tnco {

struct BisectionParameters {
  double imbalance = 0.1;       // each side holds at most ceil((1 + imbalance) n / 2) tensors, in [0, 1]
  Index kspin_replicas = 4;     // K of the replica relaxation; 0 = random balanced starts instead
  Index kspin_steps = 40;       // Adam steps of the relaxation (>= 1)
  double gamma = 0.9;           // gamma of the replica coupling (Eq. 22), in (0, 1]
  double balance_weight = 2.0;  // beta in units of (mean weighted degree) / n (> 0)
  Index random_starts = 2;      // balanced random starts when kspin_replicas = 0 (>= 1)
  Index fm_passes = 6;          // Fiduccia-Mattheyses passes per start (>= 0)

  void validate() const {
    constexpr const char* where = "BisectionParameters";
    detail::require(imbalance >= 0 && imbalance <= 1, where, "imbalance must lie in [0, 1]");
    detail::require(kspin_replicas >= 0 && kspin_replicas <= 64, where, "kspin_replicas must lie in [0, 64]");
    detail::require(kspin_steps >= 1, where, "kspin_steps must be >= 1");
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(std::isfinite(balance_weight) && balance_weight > 0, where, "balance_weight must be finite and > 0");
    detail::require(random_starts >= 1, where, "random_starts must be >= 1");
    detail::require(fm_passes >= 0, where, "fm_passes must be >= 0");
  }
};

// A weighted graph in compressed rows (both directions stored).
struct BisectionGraph {
  Index vertex_count = 0;
  std::vector<Index> offsets{0};  // row v is [offsets[v], offsets[v+1])
  std::vector<Index> targets;
  std::vector<double> weights;
  std::vector<WeightedEdge> edges;  // each once, u < v
  // pull[v] >= 0: what putting v on side 1 adds to the objective. The partition search sets it to
  // (a weight times) v's legs that leave the part being bisected, as if they were edges to a
  // terminal fixed on side 0, so that side 1 becomes the piece with few outside legs. Empty = 0.
  std::vector<double> pull;
};

// The graph of a bisection from its undirected edges (parallel edges are summed).
inline BisectionGraph make_bisection_graph(Index vertex_count, std::vector<WeightedEdge> edges) {
  BisectionGraph graph;
  graph.vertex_count = vertex_count;
  for (WeightedEdge& e : edges)
    if (e.u > e.v) std::swap(e.u, e.v);
  std::sort(edges.begin(), edges.end(), [](const WeightedEdge& a, const WeightedEdge& b) {
    return a.u != b.u ? a.u < b.u : a.v < b.v;
  });
  for (const WeightedEdge& e : edges) {
    if (!graph.edges.empty() && graph.edges.back().u == e.u && graph.edges.back().v == e.v) graph.edges.back().weight += e.weight;
    else graph.edges.push_back(e);
  }
  std::vector<Index> degree(static_cast<std::size_t>(vertex_count), 0);
  for (const WeightedEdge& e : graph.edges) {
    ++degree[static_cast<std::size_t>(e.u)];
    ++degree[static_cast<std::size_t>(e.v)];
  }
  graph.offsets.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (Index v = 0; v < vertex_count; ++v) graph.offsets[static_cast<std::size_t>(v) + 1] = graph.offsets[static_cast<std::size_t>(v)] + degree[static_cast<std::size_t>(v)];
  graph.targets.resize(static_cast<std::size_t>(graph.offsets.back()));
  graph.weights.resize(graph.targets.size());
  std::vector<Index> fill(graph.offsets.begin(), graph.offsets.end() - 1);
  for (const WeightedEdge& e : graph.edges) {
    graph.targets[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.u)])] = e.v;
    graph.weights[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.u)]++)] = e.weight;
    graph.targets[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.v)])] = e.u;
    graph.weights[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.v)]++)] = e.weight;
  }
  return graph;
}

// The weight of the edges between the sides, plus the pull of the vertices on side 1.
inline double cut_weight(const BisectionGraph& graph, const std::vector<char>& side) {
  double cut = 0;
  for (const WeightedEdge& e : graph.edges)
    if (side[static_cast<std::size_t>(e.u)] != side[static_cast<std::size_t>(e.v)]) cut += e.weight;
  for (std::size_t v = 0; v < graph.pull.size(); ++v)
    if (side[v]) cut += graph.pull[v];
  return cut;
}

namespace detail {
// What moving v to the other side removes from the objective.
inline double move_gain(const BisectionGraph& graph, const std::vector<char>& side, Index v) {
  double g = 0;
  const char own = side[static_cast<std::size_t>(v)];
  for (Index p = graph.offsets[static_cast<std::size_t>(v)]; p < graph.offsets[static_cast<std::size_t>(v) + 1]; ++p)
    g += side[static_cast<std::size_t>(graph.targets[static_cast<std::size_t>(p)])] != own ? graph.weights[static_cast<std::size_t>(p)]
                                                                                          : -graph.weights[static_cast<std::size_t>(p)];
  if (!graph.pull.empty()) g += own ? graph.pull[static_cast<std::size_t>(v)] : -graph.pull[static_cast<std::size_t>(v)];
  return g;
}

// beta [(sum x)^2 - sum x^2]: the balance penalty, multilinear (no x_i^2 terms), so that it is
// exact on +-1 spins up to the constant beta n.
class BalanceTerm {
 public:
  using Scalar = double;
  static constexpr bool multilinear = true;
  explicit BalanceTerm(double beta) : beta_(beta) {}
  double energy(ConstVectorRef<double> x) const {
    const double sum = x.sum();
    return beta_ * (sum * sum - x.squaredNorm());
  }
  void add_gradient(ConstVectorRef<double> x, double weight, VectorRef<double> g) const {
    const double sum = x.sum();
    g.array() += weight * 2 * beta_ * (sum - x.array());
  }

 private:
  double beta_;
};

inline Index max_side_size(Index n, double imbalance) {
  return std::max<Index>((n + 1) / 2, static_cast<Index>(std::ceil((1 + imbalance) * static_cast<double>(n) / 2 - 1e-9)));
}

// Fiduccia-Mattheyses: passes that move every tensor once (the best allowed move first, under
// the balance bound) and keep the best prefix; stop when a pass does not improve. `side` must
// already satisfy the bound.
inline void fm_refine(const BisectionGraph& graph, std::vector<char>& side, Index max_side, Index passes) {
  const Index n = graph.vertex_count;
  std::vector<double> gain(static_cast<std::size_t>(n));
  std::vector<std::uint32_t> stamp(static_cast<std::size_t>(n), 0);
  std::vector<char> locked(static_cast<std::size_t>(n));
  using Entry = std::tuple<double, Index, std::uint32_t>;  // gain, -vertex (lowest first on ties), stamp
  for (Index pass = 0; pass < passes; ++pass) {
    Index sizes[2] = {0, 0};
    for (Index v = 0; v < n; ++v) ++sizes[static_cast<int>(side[static_cast<std::size_t>(v)])];
    std::priority_queue<Entry> heap[2];
    for (Index v = 0; v < n; ++v) {
      const double g = move_gain(graph, side, v);
      gain[static_cast<std::size_t>(v)] = g;
      locked[static_cast<std::size_t>(v)] = 0;
      heap[static_cast<int>(side[static_cast<std::size_t>(v)])].emplace(g, -v, ++stamp[static_cast<std::size_t>(v)]);
    }
    std::vector<Index> moves;
    double total = 0, best_total = 0;
    std::size_t best_prefix = 0;
    while (true) {
      // The best move from either side that keeps the other side within the bound.
      int from = -1;
      Entry pick{};
      for (int s = 0; s < 2; ++s) {
        auto& h = heap[s];
        while (!h.empty()) {
          const auto [g, neg_v, st] = h.top();
          const Index v = -neg_v;
          if (locked[static_cast<std::size_t>(v)] || st != stamp[static_cast<std::size_t>(v)] || side[static_cast<std::size_t>(v)] != s) {
            h.pop();
            continue;
          }
          break;
        }
        // One tensor of slack during a pass, so that a balanced state can move at all; only
        // states within the bound count as the pass's best.
        if (h.empty() || sizes[1 - s] + 1 > max_side + 1) continue;
        if (from < 0 || std::get<0>(h.top()) > std::get<0>(pick)) {
          from = s;
          pick = h.top();
        }
      }
      if (from < 0) break;
      const Index v = -std::get<1>(pick);
      heap[from].pop();
      locked[static_cast<std::size_t>(v)] = 1;
      total += gain[static_cast<std::size_t>(v)];
      side[static_cast<std::size_t>(v)] = static_cast<char>(1 - from);
      --sizes[from];
      ++sizes[1 - from];
      moves.push_back(v);
      for (Index p = graph.offsets[static_cast<std::size_t>(v)]; p < graph.offsets[static_cast<std::size_t>(v) + 1]; ++p) {
        const Index u = graph.targets[static_cast<std::size_t>(p)];
        if (locked[static_cast<std::size_t>(u)]) continue;
        const double w = graph.weights[static_cast<std::size_t>(p)];
        // v joined u's side: u's edge to v is no longer cut (gain -2w), or v left it (+2w).
        gain[static_cast<std::size_t>(u)] += side[static_cast<std::size_t>(u)] == side[static_cast<std::size_t>(v)] ? -2 * w : 2 * w;
        heap[static_cast<int>(side[static_cast<std::size_t>(u)])].emplace(gain[static_cast<std::size_t>(u)], -u, ++stamp[static_cast<std::size_t>(u)]);
      }
      if (total > best_total + 1e-12 && sizes[0] <= max_side && sizes[1] <= max_side) {
        best_total = total;
        best_prefix = moves.size();
      }
    }
    for (std::size_t m = moves.size(); m > best_prefix; --m) {
      const Index v = moves[m - 1];
      side[static_cast<std::size_t>(v)] = static_cast<char>(1 - side[static_cast<std::size_t>(v)]);
    }
    if (best_prefix == 0) break;
  }
}

// Moves tensors from the larger side (the best cut change first) until it meets the bound.
inline void rebalance(const BisectionGraph& graph, std::vector<char>& side, Index max_side) {
  const Index n = graph.vertex_count;
  Index sizes[2] = {0, 0};
  for (Index v = 0; v < n; ++v) ++sizes[static_cast<int>(side[static_cast<std::size_t>(v)])];
  while (sizes[0] > max_side || sizes[1] > max_side) {
    const int big = sizes[0] > max_side ? 0 : 1;
    Index best = -1;
    double best_gain = -std::numeric_limits<double>::infinity();
    for (Index v = 0; v < n; ++v) {
      if (side[static_cast<std::size_t>(v)] != big) continue;
      const double g = move_gain(graph, side, v);
      if (g > best_gain) {
        best_gain = g;
        best = v;
      }
    }
    side[static_cast<std::size_t>(best)] = static_cast<char>(1 - big);
    --sizes[big];
    ++sizes[1 - big];
  }
}

}  // namespace detail

// A balanced bisection of `graph` (side[v] in {0, 1}, each side at most
// max(ceil(n/2), ceil((1 + imbalance) n / 2)) vertices) with a small cut: K-spin replicas (or
// random starts), each made feasible and polished by FM; the smallest cut wins. n >= 2.
inline std::vector<char> balanced_bisection(const BisectionGraph& graph, const BisectionParameters& parameters, Rng& rng) {
  parameters.validate();
  const Index n = graph.vertex_count;
  detail::require(n >= 2, "balanced_bisection", "needs at least 2 vertices, got ", n);
  const Index max_side = detail::max_side_size(n, parameters.imbalance);
  std::vector<std::vector<char>> starts;
  if (parameters.kspin_replicas > 0 && !graph.edges.empty()) {
    // The Ising form of the balanced min-cut on K relaxed replicas (see the top of the file).
    const Index k_count = parameters.kspin_replicas;
    std::vector<WeightedEdge> negated = graph.edges;
    double degree_sum = 0;
    for (WeightedEdge& e : negated) {
      degree_sum += 2 * e.weight;
      e.weight = -e.weight;
    }
    const double mean_degree = std::max(degree_sum / static_cast<double>(n), 1e-12);
    GraphCouplingParameters coupling;
    coupling.gamma = parameters.gamma;
    coupling.normalization = CouplingNormalization::max_degree;
    auto tensor = graph_replica_tensor<double>(n, negated, coupling);
    IsingQuadratic<double> cut_term(tensor.adjacency(), 0.5);  // -1/2 sum w x x: the couplings are -w
    auto temperature = std::make_shared<double>(0.0);
    // The pull as a field: side 1 is x = +1, so pull_v (1 + x_v) / 2 is pull_v/2 x_v + const.
    Vector<double> field = Vector<double>::Zero(n);
    for (std::size_t v = 0; v < graph.pull.size(); ++v) field[static_cast<Index>(v)] = 0.5 * graph.pull[v];
    auto problem = make_problem(make_hamiltonian(std::move(tensor), std::move(cut_term),
                                                 detail::BalanceTerm(parameters.balance_weight * mean_degree / static_cast<double>(n)),
                                                 LinearField<double>(std::move(field)), EntropyAnnealingTerm(temperature)),
                                Box<double>{});
    Matrix<double> theta(n, k_count);
    for (Index k = 0; k < k_count; ++k)
      for (Index v = 0; v < n; ++v) theta(v, k) = 0.05 * (2 * uniform01(rng) - 1);
    TemperatureSchedule schedule{temperature.get(), GeometricSchedule{mean_degree, 0.01 * mean_degree, parameters.kspin_steps}};
    *temperature = mean_degree;
    AdamParameters adam;
    adam.learning_rate = 0.1;
    adam.max_iterations = parameters.kspin_steps;
    Adam(adam).optimize(problem, theta, schedule);
    for (Index k = 0; k < k_count; ++k) {
      std::vector<char> side(static_cast<std::size_t>(n));
      for (Index v = 0; v < n; ++v) side[static_cast<std::size_t>(v)] = theta(v, k) >= 0 ? 1 : 0;
      starts.push_back(std::move(side));
    }
  } else {
    for (Index s = 0; s < parameters.random_starts; ++s) {
      std::vector<Index> order(static_cast<std::size_t>(n));
      for (Index v = 0; v < n; ++v) order[static_cast<std::size_t>(v)] = v;
      for (Index v = n - 1; v > 0; --v) std::swap(order[static_cast<std::size_t>(v)], order[uniform_index(rng, static_cast<std::uint64_t>(v + 1))]);
      std::vector<char> side(static_cast<std::size_t>(n), 0);
      for (Index v = 0; v < n / 2; ++v) side[static_cast<std::size_t>(order[static_cast<std::size_t>(v)])] = 1;
      starts.push_back(std::move(side));
    }
  }
  std::vector<char> best;
  double best_cut = std::numeric_limits<double>::infinity();
  for (std::vector<char>& side : starts) {
    detail::rebalance(graph, side, max_side);
    detail::fm_refine(graph, side, max_side, parameters.fm_passes);
    const double cut = cut_weight(graph, side);
    if (cut < best_cut) {
      best_cut = cut;
      best = side;
    }
  }
  return best;
}

}  // namespace kspin::tnco
