// kspin/tnco/kspin_order.hpp - the paper's K-spin formulation of contraction ordering (App. E,
// Eq. 19-22, Table 9) on the core engine: binary spins x_{a,j} = "tensor a is an operand of step
// j", a per-step penalty, a covering term, a pairwise cost, and the replica coupling of Eq. 22,
// relaxed, minimized by Adam with entropy annealing, rounded, and decoded into a valid path.
//
// ---------------------------------------------------------------- how we read Eq. 19-22
// Eq. 20 sums, at step i, over the tensors u of the *current* graph G_i, and its cost
// J_{u_i,v_i} = w_i(u, v) is the cost of contracting u and v in G_i (Eq. 19). But G_i is the
// result of the steps before i, i.e. of the very path being optimized, so Eq. 20 as written is
// not a fixed Hamiltonian. The graph of Eq. 19 is built from one given sequence G_1..G_{n-1};
// we make that sequence explicit and offer two choices (KSpinWeights):
//
//   original_graph  (the default) every step j = 0..N-2 has the N original tensors as labels
//                   (N(N-1) spins, the count of the paper's text) and w_j(u, v) = w(u, v) = the cost of contracting
//                   the original tensors u and v, the same for every j. The energy is then
//                   invariant under permuting the steps: it prefers cheap pairs and a covering of
//                   every tensor, but it cannot express *when* a pair is contracted nor the cost of
//                   contracting intermediates. The order comes from the decoder alone.
//   reference_path  the sequence G_0..G_{N-2} of a reference path P: the labels of step j
//                   are the N - j live tensors of G_j (as in Eq. 20's example, 4 + 3 + 2 spins for
//                   N = 4; N(N+1)/2 - 1 spins in all) and w_j(a, b) is the cost of contracting the
//                   live tensors a and b of G_j. The encoding of P itself has zero penalty and cost
//                   term sum_j w_j(P_j): the Hamiltonian is exact at P and a linearization around
//                   it elsewhere (once a decoded path leaves P, its graphs are not P's). The search
//                   re-linearizes: P starts as the greedy path, and a decoded path that beats P
//                   becomes the next P (`rounds`).
//
// A label stands for a set of original tensors (itself, or a live tensor of G_j); its
// representative is the smallest original tensor in the set.
//
// ---------------------------------------------------------------- the energy of one replica
// With S_j = sum_{a in L_j} x_{a,j}, Q_j = sum_{a<b in L_j} x_{a,j} x_{b,j}, and the adjacent
// pairs (a, b) of step j (sharing an index in the reference graph) with normalized cost w_j(a,b):
//   H(x) = A sum_j (2 - S_j)^2                       exactly two operands per step (Eq. 20, 1st)
//        + B sum_u prod_j (1 - x_{c_j(u), j})         every original tensor u is in an operand at
//                                                     least once (the text's first term; c_j(u) is
//                                                     the label of step j that contains u)
//        + C sum_j sum_{(a,b) adjacent} w_j(a,b) x_a x_b             the cost (Eq. 20, 2nd)
//        + D sum_j sum_{(a,b) not adjacent} x_a x_b                 outer products
// The last term is ours: Eq. 19 gives non-adjacent pairs w = 0, which would make an outer
// product (often the most expensive step) the cheapest choice. The engine needs each term affine
// in every single spin (multilinear), so the penalty is written in its multilinear form, equal to
// (2 - S)^2 on binary spins (x^2 = x):
//   (2 - S_j)^2 -> 4 - 3 S_j + 2 Q_j,     Q_j = (S_j^2 - sum_a x_a^2) / 2,
// and H = sum_j [A (4 - 3 S_j) + (2A + D) Q_j] + sum_{adjacent} (C w_j(a,b) - D) x_a x_b + B cover.
// The covering product is multilinear as it stands (one spin of each step per product).
// Weights: log2_flops (default) w = log2 F(a,b) / L, relative_flops w = F(a,b) / 2^L, with
// F(a,b) the product of the dimensions of all indices of a and b (the step's F, cost.hpp) and L the
// largest log2 F over all pairs of the model, so w lies in (0, 1].
//
// ---------------------------------------------------------------- K replicas (Eq. 21-22)
// H(x^1..x^K) = sum_k H(x^k) + sum_k sum J_{i1..ik} x^1_{i1}...x^k_{ik} with
// J_{i1..ik} = gamma^{K-k} w(i1,i2)...w(i_{k-1},i_k): core's GraphReplicaTensor on the spin graph
// whose edges are the adjacent pairs with weight w_j(a,b) (Eq. 21's E' = E, w' = w), each factor
// divided by s = max_i sum_j w_ij / coupling_strength (CouplingNormalization::custom).
//
// ---------------------------------------------------------------- relaxation and decoding
// x = (1 + tanh theta) / 2 (the LogisticBinary domain below: Box's tanh with the affine map to
// [0, 1]); Adam on H(x) - T sum binary entropy(x), T falling geometrically; theta starts at
// atanh(2 p_j - 1) + noise with p_j = 2 / |L_j| (clamped to [0.02, 0.75]), so that each step starts
// near two operands (warm_start, reference_path only: theta starts at the reference's encoding,
// x = 0.8 on its operands and 0.2 elsewhere, plus the noise). Each replica is rounded (x >= 1/2) and decoded step by step on the real
// contraction state, each label mapped to the live tensor holding its representative:
//   1. the operands named by the rounded spins, ranked by relaxed value (a live tensor's value is
//      the largest x of the labels mapped to it): the first adjacent pair in that rank order;
//   2. else (fewer than two, or none adjacent) repaired: the first ranked operand that has a
//      neighbour, with its neighbour of largest value (ties: greedy score);
//   3. else (nothing rounded to 1, or no ranked operand has a neighbour) the greedy pair
//      (greedy.hpp's score, costmod 1);
//   4. else (no two live tensors share an index: disconnected parts) the two smallest live
//      tensors, an outer product, as greedy_path ends.
// Every step contracts two distinct live tensors, so the result is always a complete valid path.
// A trial returns its best *decoded* path; the greedy reference itself is never returned (so the
// measured result is what the K-spin decoding produced, not greedy's).
//
// What it cannot do: the Hamiltonian is exact only at the reference (or not step-dependent at
// all, original_graph); the flops of a path are a sum over steps that depend on all earlier
// steps, which no fixed quadratic form in these spins expresses. It needs N(N-1) (or ~N^2/2)
// spins and an O(N^2)-term covering product per replica.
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
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace kspin::tnco {

enum class KSpinWeights {
  original_graph,  // w_j(u, v) = cost of the original u, v for every step; N(N-1) spins
  reference_path,  // w_j from the graphs G_j of a reference path (greedy, then the best decoded)
};

enum class KSpinCostScale {
  log2_flops,      // w = log2 F(a,b) / L: every step keeps a preference for cheap pairs
  relative_flops,  // w = F(a,b) / 2^L: the linearization of F itself; cheap steps get w ~ 0
};

inline std::string_view to_string(KSpinWeights w) {
  return w == KSpinWeights::original_graph ? "original_graph" : "reference_path";
}
inline std::string_view to_string(KSpinCostScale s) {
  return s == KSpinCostScale::log2_flops ? "log2_flops" : "relative_flops";
}

struct KSpinOrderParameters {
  // original_graph beat reference_path from N >= 20 and on Sycamore m12 (bench/README.md).
  KSpinWeights weights = KSpinWeights::original_graph;
  KSpinCostScale cost_scale = KSpinCostScale::log2_flops;
  Index replicas = 4;              // K (>= 1; K = 1 has no coupling), at most 256
  double gamma = 0.5;              // gamma of Eq. 22, in (0, 1]
  double coupling_strength = 1.0;  // each chain factor is w / (max weighted degree / this); finite > 0
  double step_penalty = 2.0;       // A, on (2 - S_j)^2; finite >= 0
  double coverage_penalty = 1.0;   // B, on "tensor u is never an operand"; finite >= 0
  double cost_weight = 1.0;        // C, on the pair costs w in (0, 1]; finite >= 0
  double outer_penalty = 1.0;      // D, on a pair that shares no index; finite >= 0
  Index steps = 200;               // Adam steps per relaxation (>= 1)
  double learning_rate = 0.1;      // Adam's step size on theta (finite > 0)
  double initial_spread = 0.1;     // theta's uniform noise half-width at the start (finite >= 0)
  double initial_temperature = 0.5;   // T of the entropy term at the start (finite >= 0)
  double final_temperature = 0.005;   // T at the end, in (0, initial] (or 0 when initial is 0)
  // reference_path only: start theta at the encoding of the reference (x = 0.8 on its operands,
  // 0.2 elsewhere, plus the noise) instead of p_j = 2 / |L_j|: a local search around it.
  bool warm_start = false;
  Index rounds = 3;                // relaxations per trial (re-linearizations for reference_path; >= 1)
  Index max_tensors = 4096;        // refuse larger networks (spins grow like N^2); in [2, 100000]

  void validate() const {
    constexpr const char* where = "KSpinOrderParameters";
    auto nonnegative = [&](double v, const char* name) {
      detail::require(std::isfinite(v) && v >= 0, where, name, " must be finite and >= 0");
    };
    detail::require(replicas >= 1 && replicas <= 256, where, "replicas must lie in [1, 256]");
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(std::isfinite(coupling_strength) && coupling_strength > 0, where,
                    "coupling_strength must be finite and > 0");
    nonnegative(step_penalty, "step_penalty");
    nonnegative(coverage_penalty, "coverage_penalty");
    nonnegative(cost_weight, "cost_weight");
    nonnegative(outer_penalty, "outer_penalty");
    detail::require(steps >= 1, where, "steps must be >= 1");
    detail::require(std::isfinite(learning_rate) && learning_rate > 0, where, "learning_rate must be finite and > 0");
    nonnegative(initial_spread, "initial_spread");
    nonnegative(initial_temperature, "initial_temperature");
    detail::require(std::isfinite(final_temperature) && final_temperature >= 0 &&
                        final_temperature <= initial_temperature,
                    where, "final_temperature must lie in [0, initial_temperature]");
    detail::require(!(initial_temperature > 0 && final_temperature == 0), where,
                    "final_temperature must be > 0 when initial_temperature is (the schedule is geometric)");
    detail::require(rounds >= 1, where, "rounds must be >= 1");
    detail::require(max_tensors >= 2 && max_tensors <= 100000, where, "max_tensors must lie in [2, 100000]");
  }
};

// The spin layout and weights of one Hamiltonian: plain data.
struct KSpinOrderModel {
  struct Pair {
    Index a = 0, b = 0;  // spin ids (same step), a < b
    double weight = 0;   // w_j(a, b) in (0, 1]
  };
  Index tensor_count = 0;                        // N
  KSpinWeights weights = KSpinWeights::original_graph;
  std::vector<Index> step_offset;                // spins of step j: [step_offset[j], step_offset[j+1]); size N
  std::vector<Index> representative;             // per spin: the smallest original tensor of its label
  std::vector<std::vector<Index>> coverage;      // coverage[u][j]: the spin of step j whose label contains u
  std::vector<Pair> pairs;                       // the adjacent pairs of every step
  double log2_scale = 0;                         // L, the largest log2 F(a, b)
  SsaPath reference;                             // the reference path (reference_path only)

  Index step_count() const { return tensor_count - 1; }
  Index spin_count() const { return step_offset.empty() ? 0 : step_offset.back(); }
  Index step_of(Index spin) const {
    return static_cast<Index>(std::upper_bound(step_offset.begin(), step_offset.end(), spin) - step_offset.begin()) - 1;
  }
};

namespace detail {

// Adjacent live pairs (a < b) of the state, each once, with log2 F(a, b).
inline void for_each_adjacent_pair(const ContractionState& state, const CarrierLists& carriers,
                                   const std::vector<Index>& live, std::vector<Index>& seen,
                                   const std::function<void(Index, Index, double)>& visit) {
  for (const Index a : live) {
    for (const Index i : state.indices(a))
      for (const Index b : carriers.of(i)) {
        if (b <= a || seen[static_cast<std::size_t>(b)] == a) continue;
        seen[static_cast<std::size_t>(b)] = a;
        visit(a, b, state.pair_sizes(a, b).log2_union);
      }
  }
}

inline void finish_weights(KSpinOrderModel& model, std::vector<double>& log2_costs, KSpinCostScale scale) {
  double top = 0;
  for (const double l : log2_costs) top = std::max(top, l);
  model.log2_scale = top;
  for (std::size_t p = 0; p < model.pairs.size(); ++p) {
    const double l = log2_costs[p];
    if (scale == KSpinCostScale::relative_flops) model.pairs[p].weight = std::exp2(l - top);
    else model.pairs[p].weight = top > 0 ? std::max(l / top, 1e-12) : 1.0;
  }
}

}  // namespace detail

// The model of `network` for the chosen weights; `reference` (a complete SSA path) is required for
// reference_path and ignored for original_graph. N >= 2.
inline KSpinOrderModel kspin_order_model(const Network& network, const KSpinOrderParameters& parameters,
                                         const SsaPath* reference = nullptr) {
  constexpr const char* where = "kspin_order_model";
  validate(network);
  parameters.validate();
  const Index n = network.tensor_count();
  detail::require(n >= 2, where, "needs at least 2 tensors, got ", n);
  detail::require(n <= parameters.max_tensors, where, "the network has ", n, " tensors, more than max_tensors = ",
                  parameters.max_tensors);
  KSpinOrderModel model;
  model.tensor_count = n;
  model.weights = parameters.weights;
  model.coverage.assign(static_cast<std::size_t>(n), {});
  std::vector<double> log2_costs;
  detail::ContractionState state(network);
  detail::CarrierLists carriers(network);
  std::vector<Index> seen(static_cast<std::size_t>(2 * n), -1);
  std::vector<Index> live(static_cast<std::size_t>(n));
  for (Index t = 0; t < n; ++t) live[static_cast<std::size_t>(t)] = t;

  if (parameters.weights == KSpinWeights::original_graph) {
    std::vector<std::tuple<Index, Index, double>> base;
    detail::for_each_adjacent_pair(state, carriers, live, seen,
                                   [&](Index a, Index b, double l) { base.emplace_back(a, b, l); });
    for (Index j = 0; j < n - 1; ++j) {
      const Index offset = j * n;
      model.step_offset.push_back(offset);
      for (Index u = 0; u < n; ++u) {
        model.representative.push_back(u);
        model.coverage[static_cast<std::size_t>(u)].push_back(offset + u);
      }
      for (const auto& [a, b, l] : base) {
        model.pairs.push_back({offset + a, offset + b, 0});
        log2_costs.push_back(l);
      }
    }
    model.step_offset.push_back((n - 1) * n);
  } else {
    detail::require(reference != nullptr, where, "weights = reference_path needs a reference path");
    validate_ssa_path(n, *reference, "kspin_order_model: reference");
    model.reference = *reference;
    std::vector<Index> owner(static_cast<std::size_t>(n));        // original -> live id
    std::vector<std::vector<Index>> members(static_cast<std::size_t>(2 * n));
    std::vector<Index> minimum(static_cast<std::size_t>(2 * n), 0);
    std::vector<Index> spin_of(static_cast<std::size_t>(2 * n), -1);
    for (Index t = 0; t < n; ++t) {
      owner[static_cast<std::size_t>(t)] = t;
      members[static_cast<std::size_t>(t)] = {t};
      minimum[static_cast<std::size_t>(t)] = t;
    }
    std::vector<Index> union_indices;
    Index next_spin = 0;
    for (Index j = 0; j < n - 1; ++j) {
      model.step_offset.push_back(next_spin);
      for (const Index a : live) {  // live is sorted: the new id is always the largest
        spin_of[static_cast<std::size_t>(a)] = next_spin++;
        model.representative.push_back(minimum[static_cast<std::size_t>(a)]);
      }
      for (Index u = 0; u < n; ++u)
        model.coverage[static_cast<std::size_t>(u)].push_back(spin_of[static_cast<std::size_t>(owner[static_cast<std::size_t>(u)])]);
      std::fill(seen.begin(), seen.end(), -1);
      detail::for_each_adjacent_pair(state, carriers, live, seen, [&](Index a, Index b, double l) {
        model.pairs.push_back({spin_of[static_cast<std::size_t>(a)], spin_of[static_cast<std::size_t>(b)], 0});
        log2_costs.push_back(l);
      });
      const PathStep& step = reference->steps[static_cast<std::size_t>(j)];
      union_indices.clear();
      state.visit_union(step[0], step[1], [&](Index i, Index) { union_indices.push_back(i); });
      const Index result = state.contract(step[0], step[1]);
      carriers.replace(step[0], step[1], result, union_indices, state.indices(result));
      std::vector<Index>& merged = members[static_cast<std::size_t>(result)];
      for (const Index operand : step) {
        for (const Index u : members[static_cast<std::size_t>(operand)]) {
          merged.push_back(u);
          owner[static_cast<std::size_t>(u)] = result;
        }
      }
      minimum[static_cast<std::size_t>(result)] =
          std::min(minimum[static_cast<std::size_t>(step[0])], minimum[static_cast<std::size_t>(step[1])]);
      std::erase_if(live, [&](Index t) { return t == step[0] || t == step[1]; });
      live.push_back(result);
    }
    model.step_offset.push_back(next_spin);
  }
  detail::finish_weights(model, log2_costs, parameters.cost_scale);
  return model;
}

// ---------------------------------------------------------------- the local terms and domain
namespace detail {

// sum_j [A (4 - 3 S_j) + (2A + D) Q_j]: the multilinear form of A (2 - S_j)^2 plus D on every pair
// of step j (the adjacent pairs get -D back through the IsingQuadratic term).
class KSpinStepTerm {
 public:
  using Scalar = double;
  static constexpr bool multilinear = true;
  KSpinStepTerm(std::shared_ptr<const std::vector<Index>> offsets, double step_penalty, double outer_penalty)
      : offsets_(std::move(offsets)), a_(step_penalty), pair_(2 * step_penalty + outer_penalty) {}
  Index size() const { return offsets_->back(); }
  double energy(ConstVectorRef<double> x) const {
    double total = 0;
    for (std::size_t j = 0; j + 1 < offsets_->size(); ++j) {
      const Index begin = (*offsets_)[j], count = (*offsets_)[j + 1] - begin;
      const double s = x.segment(begin, count).sum();
      const double q = 0.5 * (s * s - x.segment(begin, count).squaredNorm());
      total += a_ * (4 - 3 * s) + pair_ * q;
    }
    return total;
  }
  void add_gradient(ConstVectorRef<double> x, double weight, VectorRef<double> g) const {
    for (std::size_t j = 0; j + 1 < offsets_->size(); ++j) {
      const Index begin = (*offsets_)[j], count = (*offsets_)[j + 1] - begin;
      const double s = x.segment(begin, count).sum();
      for (Index i = begin; i < begin + count; ++i) g[i] += weight * (-3 * a_ + pair_ * (s - x[i]));
    }
  }

 private:
  std::shared_ptr<const std::vector<Index>> offsets_;
  double a_, pair_;
};

// B sum_u prod_j (1 - x_{c_j(u)}): 1 exactly when original tensor u is in no operand.
class KSpinCoverageTerm {
 public:
  using Scalar = double;
  static constexpr bool multilinear = true;
  KSpinCoverageTerm(std::shared_ptr<const std::vector<std::vector<Index>>> coverage, Index size, double weight)
      : coverage_(std::move(coverage)), size_(size), b_(weight) {}
  Index size() const { return size_; }
  double energy(ConstVectorRef<double> x) const {
    if (b_ == 0) return 0;
    double total = 0;
    for (const std::vector<Index>& spins : *coverage_) {
      double product = 1;
      for (const Index s : spins) product *= 1 - x[s];
      total += product;
    }
    return b_ * total;
  }
  void add_gradient(ConstVectorRef<double> x, double weight, VectorRef<double> g) const {
    if (b_ == 0) return;
    std::vector<double> suffix;
    for (const std::vector<Index>& spins : *coverage_) {
      suffix.assign(spins.size() + 1, 1.0);
      for (std::size_t p = spins.size(); p-- > 0;) suffix[p] = suffix[p + 1] * (1 - x[spins[p]]);
      double prefix = 1;
      for (std::size_t p = 0; p < spins.size(); ++p) {
        g[spins[p]] -= weight * b_ * prefix * suffix[p + 1];
        prefix *= 1 - x[spins[p]];
      }
    }
  }

 private:
  std::shared_ptr<const std::vector<std::vector<Index>>> coverage_;
  Index size_;
  double b_;
};


}  // namespace detail


// The K-replica Hamiltonian of `model` on the engine: GraphReplicaTensor on the adjacent-pair
// graph (Eq. 21-22), IsingQuadratic with C w - D on the adjacent pairs, the step term, the
// covering term and the entropy term (T read through `temperature`; *temperature = 0 removes it).
inline auto kspin_order_hamiltonian(const KSpinOrderModel& model, const KSpinOrderParameters& parameters,
                                    std::shared_ptr<const double> temperature) {
  parameters.validate();
  const Index m = model.spin_count();
  detail::require(m >= 2, "kspin_order_hamiltonian", "the model has no spins");
  std::vector<WeightedEdge> cost_edges, ising_edges;
  cost_edges.reserve(model.pairs.size());
  ising_edges.reserve(model.pairs.size());
  for (const KSpinOrderModel::Pair& p : model.pairs) {
    cost_edges.push_back({p.a, p.b, p.weight});
    ising_edges.push_back({p.a, p.b, parameters.cost_weight * p.weight - parameters.outer_penalty});
  }
  SparseTransfer<double> cost_graph(symmetric_adjacency<double>(m, cost_edges));
  const double degree = cost_graph.max_abs_row_sum();
  GraphCouplingParameters coupling;
  coupling.gamma = parameters.gamma;
  coupling.normalization = CouplingNormalization::custom;
  coupling.custom_scale = degree > 0 ? degree / parameters.coupling_strength : 1.0;
  GraphReplicaTensor<SparseTransfer<double>> tensor(std::move(cost_graph), coupling);
  IsingQuadratic<double> pairs(SparseTransfer<double>(symmetric_adjacency<double>(m, ising_edges)));
  auto offsets = std::make_shared<const std::vector<Index>>(model.step_offset);
  auto coverage = std::make_shared<const std::vector<std::vector<Index>>>(model.coverage);
  return make_hamiltonian(std::move(tensor), std::move(pairs),
                          detail::KSpinStepTerm(offsets, parameters.step_penalty, parameters.outer_penalty),
                          detail::KSpinCoverageTerm(coverage, m, parameters.coverage_penalty),
                          BinaryEntropyAnnealingTerm(std::move(temperature)));
}

// The binary spins of a complete path in the model's layout: at step j each operand sets the spin
// of the label of step j that contains the operand's smallest original tensor. For original_graph
// (every path) and for the model's own reference path, decoding the result gives the path back.
inline Vector<double> kspin_encode_path(const Network& network, const KSpinOrderModel& model, const SsaPath& path) {
  validate_ssa_path(network.tensor_count(), path, "kspin_encode_path: path");
  detail::require(network.tensor_count() == model.tensor_count, "kspin_encode_path",
                  "the model is for ", model.tensor_count, " tensors, the network has ", network.tensor_count());
  const Index n = model.tensor_count;
  std::vector<Index> minimum(static_cast<std::size_t>(2 * n));
  for (Index t = 0; t < n; ++t) minimum[static_cast<std::size_t>(t)] = t;
  Vector<double> x = Vector<double>::Zero(model.spin_count());
  for (Index j = 0; j < n - 1; ++j) {
    const PathStep& step = path.steps[static_cast<std::size_t>(j)];
    for (const Index operand : step)
      x[model.coverage[static_cast<std::size_t>(minimum[static_cast<std::size_t>(operand)])][static_cast<std::size_t>(j)]] = 1;
    minimum[static_cast<std::size_t>(n + j)] =
        std::min(minimum[static_cast<std::size_t>(step[0])], minimum[static_cast<std::size_t>(step[1])]);
  }
  return x;
}

// Decodes one replica x (relaxed or binary, one value per spin) into a complete valid SSA path by
// the rule at the top of this file.
inline SsaPath kspin_decode(const Network& network, const KSpinOrderModel& model, ConstVectorRef<double> x) {
  constexpr const char* where = "kspin_decode";
  validate(network);
  const Index n = network.tensor_count();
  detail::require(n == model.tensor_count, where, "the model is for ", model.tensor_count,
                  " tensors, the network has ", n);
  detail::require(x.size() == model.spin_count(), where, "x must have ", model.spin_count(), " entries, got ", x.size());
  detail::require_finite(x, where, "x");
  detail::ContractionState state(network);
  detail::CarrierLists carriers(network);
  std::vector<Index> owner(static_cast<std::size_t>(n));
  std::vector<std::vector<Index>> members(static_cast<std::size_t>(2 * n));
  for (Index t = 0; t < n; ++t) {
    owner[static_cast<std::size_t>(t)] = t;
    members[static_cast<std::size_t>(t)] = {t};
  }
  constexpr double none = -std::numeric_limits<double>::infinity();
  std::vector<double> value(static_cast<std::size_t>(2 * n), none);
  std::vector<Index> mark(static_cast<std::size_t>(2 * n), -1);
  std::vector<Index> live(static_cast<std::size_t>(n));
  for (Index t = 0; t < n; ++t) live[static_cast<std::size_t>(t)] = t;
  std::vector<Index> ranked, union_indices;
  auto key_of = [&](Index a, Index b) {
    const detail::ContractionState::PairSizes sizes = state.pair_sizes(a, b);
    return detail::greedy_key(sizes.log2_result, state.log2_size(a), state.log2_size(b), 1.0);
  };
  // Calls f(b) for every live neighbour b of a (once each); stamp must be unique per call.
  Index stamp = 0;
  auto for_each_neighbour = [&](Index a, auto&& f) {
    ++stamp;
    for (const Index i : state.indices(a))
      for (const Index b : carriers.of(i)) {
        if (b == a || mark[static_cast<std::size_t>(b)] == stamp) continue;
        mark[static_cast<std::size_t>(b)] = stamp;
        f(b);
      }
  };
  SsaPath path;
  path.steps.reserve(static_cast<std::size_t>(n - 1));
  for (Index j = 0; j < n - 1; ++j) {
    for (const Index t : live) value[static_cast<std::size_t>(t)] = none;
    for (Index s = model.step_offset[static_cast<std::size_t>(j)]; s < model.step_offset[static_cast<std::size_t>(j) + 1]; ++s) {
      const Index t = owner[static_cast<std::size_t>(model.representative[static_cast<std::size_t>(s)])];
      value[static_cast<std::size_t>(t)] = std::max(value[static_cast<std::size_t>(t)], x[s]);
    }
    ranked.clear();
    for (const Index t : live)
      if (value[static_cast<std::size_t>(t)] >= 0.5) ranked.push_back(t);
    std::stable_sort(ranked.begin(), ranked.end(), [&](Index a, Index b) {
      return value[static_cast<std::size_t>(a)] > value[static_cast<std::size_t>(b)];
    });
    Index first = -1, second = -1;
    // 1. the first adjacent pair of rounded operands in rank order.
    for (std::size_t p = 0; p < ranked.size() && first < 0; ++p) {
      Index best_q = -1;
      for_each_neighbour(ranked[p], [&](Index) {});
      const Index neighbours_stamp = stamp;
      for (std::size_t q = p + 1; q < ranked.size(); ++q)
        if (mark[static_cast<std::size_t>(ranked[q])] == neighbours_stamp) {
          best_q = static_cast<Index>(q);
          break;
        }
      if (best_q >= 0) {
        first = ranked[p];
        second = ranked[static_cast<std::size_t>(best_q)];
      }
    }
    // 2. repair: the first ranked operand with a neighbour, and its neighbour of largest value.
    for (std::size_t p = 0; p < ranked.size() && first < 0; ++p) {
      Index best = -1;
      double best_value = none, best_key = 0;
      for_each_neighbour(ranked[p], [&](Index b) {
        const double v = value[static_cast<std::size_t>(b)];
        const double key = key_of(ranked[p], b);
        if (best < 0 || v > best_value || (v == best_value && (key < best_key || (key == best_key && b < best)))) {
          best = b;
          best_value = v;
          best_key = key;
        }
      });
      if (best >= 0) {
        first = ranked[p];
        second = best;
      }
    }
    // 3. the greedy pair.
    if (first < 0) {
      double best_key = 0;
      for (const Index a : live)
        for_each_neighbour(a, [&](Index b) {
          if (b < a) return;
          const double key = key_of(a, b);
          if (first < 0 || key < best_key) {
            first = a;
            second = b;
            best_key = key;
          }
        });
    }
    // 4. an outer product of the two smallest live tensors.
    if (first < 0) {
      std::vector<Index> by_size = live;
      std::stable_sort(by_size.begin(), by_size.end(),
                       [&](Index a, Index b) { return state.log2_size(a) < state.log2_size(b); });
      first = by_size[0];
      second = by_size[1];
    }
    if (first > second) std::swap(first, second);
    union_indices.clear();
    state.visit_union(first, second, [&](Index i, Index) { union_indices.push_back(i); });
    const Index result = state.contract(first, second);
    carriers.replace(first, second, result, union_indices, state.indices(result));
    for (const Index operand : {first, second})
      for (const Index u : members[static_cast<std::size_t>(operand)]) {
        members[static_cast<std::size_t>(result)].push_back(u);
        owner[static_cast<std::size_t>(u)] = result;
      }
    std::erase_if(live, [&](Index t) { return t == first || t == second; });
    live.push_back(result);
    path.steps.push_back({first, second});
  }
  return path;
}

// ---------------------------------------------------------------- one relaxation
struct KSpinRelaxation {
  std::vector<SsaPath> paths;   // one decoded path per replica
  Matrix<double> spins;         // the relaxed spins at the end (spin_count x K)
  Status status = Status::iteration_limit;
};

// Adam on the model's Hamiltonian from a start drawn from rng, then every replica decoded.
// `should_stop()` is asked at every Adam step (a deadline); the replicas are decoded where it stops.
template <class ShouldStop>
KSpinRelaxation kspin_relax(const Network& network, const KSpinOrderModel& model, const KSpinOrderParameters& parameters,
                            Rng& rng, ShouldStop&& should_stop) {
  auto temperature = std::make_shared<double>(parameters.initial_temperature);
  auto problem = make_problem(kspin_order_hamiltonian(model, parameters, temperature), LogisticBinary<double>{});
  const Index m = model.spin_count(), k_count = parameters.replicas;
  Matrix<double> theta(m, k_count);
  for (Index k = 0; k < k_count; ++k)
    for (Index j = 0; j < model.step_count(); ++j) {
      const Index begin = model.step_offset[static_cast<std::size_t>(j)];
      const Index count = model.step_offset[static_cast<std::size_t>(j) + 1] - begin;
      const double p = std::clamp(2.0 / static_cast<double>(count), 0.02, 0.75);
      const double centre = std::atanh(2 * p - 1);
      for (Index s = begin; s < begin + count; ++s)
        theta(s, k) = centre + parameters.initial_spread * (2 * uniform01(rng) - 1);
    }
  if (parameters.warm_start && model.weights == KSpinWeights::reference_path) {
    const Vector<double> encoded = kspin_encode_path(network, model, model.reference);
    const double on = std::atanh(0.6), off = std::atanh(-0.6);  // x = 0.8 and 0.2
    for (Index k = 0; k < k_count; ++k)
      for (Index s = 0; s < m; ++s)
        theta(s, k) = (encoded[s] > 0.5 ? on : off) + parameters.initial_spread * (2 * uniform01(rng) - 1);
  }
  // Stops Adam when should_stop() says so (a deadline), after the schedule has set the step's temperature.
  struct StopWhen {
    std::remove_reference_t<ShouldStop>* should_stop;
    bool on_step(const StepInfo<Matrix<double>>&) { return (*should_stop)(); }
  };
  TemperatureSchedule schedule{temperature.get(),
                               GeometricSchedule{parameters.initial_temperature, parameters.final_temperature, parameters.steps}};
  AdamParameters adam;
  adam.learning_rate = parameters.learning_rate;
  adam.max_iterations = parameters.steps;
  KSpinRelaxation out;
  out.status = Adam(adam).optimize(problem, theta, schedule, StopWhen{&should_stop}).status;
  out.spins = (0.5 * (1.0 + theta.array().tanh())).matrix();
  for (Index k = 0; k < k_count; ++k) out.paths.push_back(kspin_decode(network, model, out.spins.col(k)));
  return out;
}

// ---------------------------------------------------------------- the anytime search
// Trials through detail::run_trials (trial t seeded by mix_seed(budget.seed, t)): each runs `rounds`
// relaxations and returns its best decoded path. reference_path: the first model is built around
// the greedy path (greedy_path, deterministic), and a decoded path better than the current
// reference becomes the reference of the next round. original_graph: one model for all.
// Networks of one tensor give the empty path. The result is the formulation's own (it may be
// worse than greedy's; find_path keeps the better of the two). Callbacks as in search.hpp.
template <class... Callbacks>
SearchResult kspin_order_search(const Network& network, const KSpinOrderParameters& parameters, const Budget& budget,
                                Objective objective, Callbacks&&... callbacks) {
  static_assert(detail::check_path_callbacks<Callbacks...>());
  validate(network);
  parameters.validate();
  detail::validate_search_budget(budget, "Budget");
  const Index n = network.tensor_count();
  detail::require(n <= parameters.max_tensors, "kspin_order_search", "the network has ", n,
                  " tensors, more than max_tensors = ", parameters.max_tensors);
  detail::begin_all(network, callbacks...);
  if (n == 1) {
    SearchResult single = detail::single_result(network, SsaPath{}, Stopwatch{});
    single.method = Method::kspin;
    detail::step_all(PathProgress{single.cost, single.time_s, 0}, callbacks...);
    detail::end_all(single, callbacks...);
    return single;
  }
  const SsaPath greedy = greedy_path(network);
  std::optional<KSpinOrderModel> shared_model;
  if (parameters.weights == KSpinWeights::original_graph) shared_model = kspin_order_model(network, parameters);
  else shared_model = kspin_order_model(network, parameters, &greedy);
  SearchResult result = detail::run_trials(
      network, budget, objective,
      [&](std::int64_t, Rng& rng, auto&& deadline_reached) {
        std::optional<KSpinOrderModel> own;
        const KSpinOrderModel* model = &*shared_model;
        ContractionCost reference_cost = contraction_cost(network, greedy);
        std::optional<SsaPath> best;
        ContractionCost best_cost;
        for (Index round = 0; round < parameters.rounds; ++round) {
          KSpinRelaxation relaxed = kspin_relax(network, *model, parameters, rng, deadline_reached);
          bool improved_reference = false;
          for (SsaPath& path : relaxed.paths) {
            const ContractionCost cost = contraction_cost(network, path);
            if (!best || better(cost, best_cost, objective)) {
              best = path;
              best_cost = cost;
            }
          }
          if (parameters.weights == KSpinWeights::reference_path && better(best_cost, reference_cost, objective)) {
            reference_cost = best_cost;
            improved_reference = true;
          }
          if (deadline_reached()) break;
          if (improved_reference && round + 1 < parameters.rounds) {
            own = kspin_order_model(network, parameters, &*best);
            model = &*own;
          }
        }
        return std::move(*best);
      },
      callbacks...);
  result.method = Method::kspin;
  detail::end_all(result, callbacks...);
  return result;
}

}  // namespace kspin::tnco
