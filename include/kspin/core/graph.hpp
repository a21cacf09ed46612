// kspin/core/graph.hpp - weighted undirected graphs as symmetric sparse matrices, and the
// spectral radius used to normalize the replica coupling.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/transfer.hpp"
#include "kspin/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <string>
#include <utility>
#include <vector>

namespace kspin {

// One undirected edge {u, v} with weight w; vertex ids are 0-based.
struct WeightedEdge {
  Index u = 0;
  Index v = 0;
  double weight = 1.0;
};

// The largest absolute weight sum validate_edges accepts: 4 x 1e307 < DBL_MAX = 1.8e308, so
// cuts, fields and doubled gains stay finite.
inline constexpr double max_total_weight = 1e307;

// Checks an edge list: vertex_count >= 1, every id in [0, vertex_count), no self-loop, no
// duplicate edge (in either orientation), no NaN/Inf weight, and the weights' absolute sum at
// most max_total_weight. Throws std::invalid_argument whose message (prefixed by `where`) names
// the offending edge by its position in `edges`. O(m log m) time and 24 bytes of scratch per
// edge, nothing per vertex pair: dense graphs are checked too.

inline void validate_edges(Index vertex_count, const std::vector<WeightedEdge>& edges,
                           const char* where = "symmetric_adjacency") {
  detail::require(vertex_count >= 1, where, "vertex_count must be >= 1 (the graph is empty)");
  double total = 0;  // sum |w|; finite while every partial sum is (each term is checked first)
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const WeightedEdge& edge = edges[e];
    detail::require(edge.u >= 0 && edge.u < vertex_count && edge.v >= 0 && edge.v < vertex_count,
                    where, "edges[", e, "] has a vertex id outside [0, vertex_count)");
    detail::require(edge.u != edge.v, where, "edges[", e, "] is a self-loop");
    detail::require(std::isfinite(edge.weight), where, "edges[", e, "] has a NaN or Inf weight");
    total += std::abs(edge.weight);
    detail::require(total <= max_total_weight, where, "the weights' absolute sum exceeds 1e307 at edges[", e,
                    "] (a cut would overflow; scale the weights down)");
  }
  std::vector<std::pair<Index, Index>> keys;
  keys.reserve(edges.size());
  for (const WeightedEdge& edge : edges) keys.emplace_back(std::min(edge.u, edge.v), std::max(edge.u, edge.v));
  std::vector<std::size_t> order(edges.size());
  for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  for (std::size_t r = 1; r < order.size(); ++r) {
    if (keys[order[r]] == keys[order[r - 1]]) {
      detail::fail(where, "edges[", order[r], "] duplicates edges[", order[r - 1], "]");
    }
  }
}

// The symmetric adjacency W with W(u,v) = W(v,u) = w for every edge: the w(i, j) of Eq. 11-12.
// Throws std::invalid_argument as validate_edges does (before Eigen would silently sum a
// duplicate).
template <RealSpinScalar S = double>
SparseMatrix<S> symmetric_adjacency(Index vertex_count, const std::vector<WeightedEdge>& edges) {
  validate_edges(vertex_count, edges, "symmetric_adjacency");
  std::vector<Eigen::Triplet<S>> triplets;
  triplets.reserve(2 * edges.size());
  for (const WeightedEdge& edge : edges) {
    triplets.emplace_back(static_cast<int>(edge.u), static_cast<int>(edge.v), static_cast<S>(edge.weight));
    triplets.emplace_back(static_cast<int>(edge.v), static_cast<int>(edge.u), static_cast<S>(edge.weight));
  }
  SparseMatrix<S> adjacency(vertex_count, vertex_count);
  adjacency.setFromTriplets(triplets.begin(), triplets.end());
  adjacency.makeCompressed();
  return adjacency;
}

// Settings of the power iteration that estimates the spectral radius.
struct PowerIterationParameters {
  int max_iterations = 1000;       // hard cap on matrix-vector products
  double relative_tolerance = 1e-10;  // stop when successive estimates agree to this

  void validate() const {
    constexpr const char* where = "PowerIterationParameters";
    detail::require(max_iterations >= 1, where, "max_iterations must be >= 1");
    detail::require(relative_tolerance > 0 && std::isfinite(relative_tolerance), where,
                    "relative_tolerance must be finite and > 0");
  }
};

template <class Real> struct SpectralRadiusEstimate {
  Real value = 0;         // |T v| for the last unit iterate v: a lower bound on rho for symmetric T
  int iterations = 0;     // matrix-vector products used
  // converged: successive estimates agreed to relative_tolerance (or T v = 0);
  // iteration_limit: max_iterations products without that agreement;
  // stopped_by_callback: should_stop() said so (after at least one product).
  Status status = Status::iteration_limit;
};

// Spectral radius rho(T) = max |lambda| of a symmetric operator by power iteration:
// v <- T v / |T v|, and rho ~ |T v| for unit v (this converges also when -rho is an
// eigenvalue, as on bipartite graphs). For symmetric T every estimate is <= rho and increases
// towards it; how fast depends on the gap between |lambda_1| and |lambda_2|, so a tolerance on
// successive estimates can stop while the value is still a little below rho (about 1e-3
// relative has been seen on random signed graphs). That is harmless for normalization, which
// only needs the right scale. The start vector is deterministic, so the result is the same on
// every run. For a non-symmetric operator the estimate is not guaranteed; use
// CouplingNormalization::max_degree or a custom scale there. `should_stop()` is asked after each
// product (a deadline: the estimate so far is a lower bound for symmetric T); by default never.
template <class Op, class ShouldStop>
  requires std::predicate<ShouldStop&>
SpectralRadiusEstimate<RealOf<typename Op::Scalar>> spectral_radius_estimate(const Op& op, PowerIterationParameters parameters,
                                                                             ShouldStop&& should_stop) {
  static_assert(check_transfer_operator<Op>());
  parameters.validate();
  using S = typename Op::Scalar;
  using Real = RealOf<S>;
  const Index n = op.size();
  Vector<S> v(n), w(n);
  // A fixed, non-constant start so that it is not orthogonal to the leading eigenvector of
  // signed matrices either; deterministic across platforms.
  for (Index i = 0; i < n; ++i) v[i] = S(Real(1) + Real(0.25) * static_cast<Real>((i * 7919) % 13) / Real(13));
  v.normalize();
  SpectralRadiusEstimate<Real> result;
  for (int iteration = 0; iteration < parameters.max_iterations; ++iteration) {
    op.apply(v, w);
    result.iterations = iteration + 1;
    const Real norm = w.norm();
    if (norm == Real(0)) {  // T v = 0: v is in the null space, and a zero operator has rho = 0
      result.value = 0;
      result.status = Status::converged;
      return result;
    }
    const Real previous = result.value;
    result.value = norm;
    v = w / norm;
    if (iteration > 0 &&
        std::abs(result.value - previous) <= static_cast<Real>(parameters.relative_tolerance) * result.value) {
      result.status = Status::converged;
      break;
    }
    if (iteration + 1 < parameters.max_iterations && should_stop()) {
      result.status = Status::stopped_by_callback;
      break;
    }
  }
  return result;
}
template <class Op>
SpectralRadiusEstimate<RealOf<typename Op::Scalar>> spectral_radius_estimate(const Op& op,
                                                                             PowerIterationParameters parameters = {}) {
  return spectral_radius_estimate(op, parameters, [] { return false; });
}

// The value of spectral_radius_estimate().
template <class Op>
RealOf<typename Op::Scalar> spectral_radius(const Op& op, PowerIterationParameters parameters = {}) {
  return spectral_radius_estimate(op, parameters).value;
}

}  // namespace kspin
