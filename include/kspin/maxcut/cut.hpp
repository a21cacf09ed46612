// kspin/maxcut/cut.hpp - the Ising form of Max-Cut (Eq. 12) and a partition with incremental
// flip gains, the state every combinatorial search of this folder works on.
#pragma once

#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/graph_io.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace kspin::maxcut {

// Compressed adjacency lists of an undirected graph: the neighbours of v are
// neighbor[offset[v] .. offset[v+1]) with weights weight[...] (each edge appears twice).
struct Adjacency {
  Index vertex_count = 0;
  std::vector<std::int64_t> offset;
  std::vector<std::int32_t> neighbor;
  std::vector<double> weight;
  double total_weight = 0;        // sum of w_ij over the edges
  double max_weighted_degree = 0; // max_i sum_j |w_ij|
  bool integer_weights = true;    // every w_ij is an integer (then every gain is one)

  Index degree(Index v) const { return static_cast<Index>(offset[v + 1] - offset[v]); }
  // 2 m / n, the mean number of neighbours.
  double mean_degree() const {
    return vertex_count > 0 ? static_cast<double>(neighbor.size()) / static_cast<double>(vertex_count) : 0.0;
  }
};

// Throws std::invalid_argument for a graph without vertices, too many vertices, or a bad edge (an
// id out of range, a self-loop, a duplicate, a NaN or infinite weight; validate_edges names it).
// O(m log m), nothing per vertex pair.
inline void validate_graph(const Graph& graph) {
  constexpr const char* where = "make_adjacency";
  detail::require(graph.vertex_count >= 1, where, "the graph has no vertices");
  detail::require(graph.vertex_count <= detail::max_vertex_count, where, "too many vertices");
  validate_edges(graph.vertex_count, graph.edges);  // names the bad edge (symmetric_adjacency's messages)
}

// Validates the graph (validate_graph) and builds its adjacency lists.
inline Adjacency make_adjacency(const Graph& graph) {
  validate_graph(graph);
  Adjacency adjacency;
  const Index n = graph.vertex_count;
  adjacency.vertex_count = n;
  adjacency.offset.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const WeightedEdge& e : graph.edges) {
    ++adjacency.offset[static_cast<std::size_t>(e.u) + 1];
    ++adjacency.offset[static_cast<std::size_t>(e.v) + 1];
  }
  for (Index v = 0; v < n; ++v) adjacency.offset[v + 1] += adjacency.offset[v];
  adjacency.neighbor.resize(2 * graph.edges.size());
  adjacency.weight.resize(2 * graph.edges.size());
  std::vector<std::int64_t> next(adjacency.offset.begin(), adjacency.offset.end() - 1);
  std::vector<double> degree(static_cast<std::size_t>(n), 0.0);
  for (const WeightedEdge& e : graph.edges) {
    const auto place = [&](Index from, Index to) {
      const std::int64_t slot = next[from]++;
      adjacency.neighbor[slot] = static_cast<std::int32_t>(to);
      adjacency.weight[slot] = e.weight;
      degree[from] += std::abs(e.weight);
    };
    place(e.u, e.v);
    place(e.v, e.u);
    adjacency.total_weight += e.weight;
    adjacency.integer_weights = adjacency.integer_weights && e.weight == std::round(e.weight);
  }
  for (const double d : degree) adjacency.max_weighted_degree = std::max(adjacency.max_weighted_degree, d);
  return adjacency;
}

namespace detail {
// Throws std::invalid_argument unless `spins` has one -1 or +1 per vertex of a graph of n vertices.
inline void require_spins(const Spins& spins, Index vertex_count, const char* where) {
  detail::require(static_cast<Index>(spins.size()) == vertex_count, where, "spins has ", spins.size(),
                  " entries, the graph has ", vertex_count, " vertices");
  for (std::size_t i = 0; i < spins.size(); ++i)
    detail::require(spins[i] == 1 || spins[i] == -1, where, "spins[", i, "] must be -1 or +1");
}
// The graph as validate_graph checks it (so that a sum cannot overflow or count an edge twice),
// and the spins; O(m log m), for the one-off recounts below.
inline void require_partition(const Graph& graph, const Spins& spins, const char* where) {
  validate_graph(graph);
  require_spins(spins, graph.vertex_count, where);
}
}  // namespace detail

// H(x) = sum over edges of w_ij x_i x_j (Eq. 12): minimizing H maximizes the cut.
inline double ising_energy(const Graph& graph, const Spins& spins) {
  detail::require_partition(graph, spins, "ising_energy");
  double energy = 0;
  for (const WeightedEdge& e : graph.edges) energy += e.weight * spins[e.u] * spins[e.v];
  return energy;
}

// cut(x) = sum over edges of w_ij (1 - x_i x_j) / 2 = (W_total - H(x)) / 2: the weight of the
// edges whose ends lie on different sides.
inline double cut_value(const Graph& graph, const Spins& spins) {
  detail::require_partition(graph, spins, "cut_value");
  double cut = 0;
  for (const WeightedEdge& e : graph.edges)
    if (spins[e.u] != spins[e.v]) cut += e.weight;
  return cut;
}

// A partition with the gain of flipping each vertex, kept exact under flips in O(degree):
// gain_i = x_i sum_j w_ij x_j is the change of the cut when x_i changes sign.
// It points to its Adjacency instead of copying it, on purpose: the adjacency is O(m), read-only
// and shared by every state of a search (one per thread, trial and polish step), so `adjacency`
// must outlive the state. Flips mutate the state: share a CutState between threads only
// read-only; several states on one Adjacency in several threads are safe.
class CutState {
 public:
  explicit CutState(const Adjacency& adjacency) : adjacency_(&adjacency) {
    const auto n = static_cast<std::size_t>(adjacency.vertex_count);
    spins_.assign(n, 1);
    gain_.assign(n, 0.0);
    recompute();
  }

  // Replaces the partition; O(n + m).
  void assign(const Spins& spins) {
    detail::require_spins(spins, adjacency_->vertex_count, "CutState::assign");
    spins_ = spins;
    recompute();
  }

  // Recomputes every gain and the cut from the spins.
  void recompute() {
    const Adjacency& a = *adjacency_;
    cut_ = 0;
    for (Index v = 0; v < a.vertex_count; ++v) {
      double field = 0, weight_sum = 0;
      for (std::int64_t s = a.offset[v]; s < a.offset[v + 1]; ++s) {
        field += a.weight[s] * spins_[a.neighbor[s]];
        weight_sum += a.weight[s];
      }
      gain_[v] = spins_[v] * field;
      // (weight_sum - gain_v) / 2 is the cut weight at v; every edge has two ends.
      cut_ += 0.25 * (weight_sum - gain_[v]);
    }
  }

  // Flips x_v: the cut grows by gain(v); the gains of v and its neighbours are updated.
  // `on_gain_change(u, old_gain, new_gain)` sees every changed gain (for gain indexes).
  template <class OnGainChange> void flip(Index v, OnGainChange&& on_gain_change) {
    const Adjacency& a = *adjacency_;
    const std::int8_t before = spins_[v];
    cut_ += gain_[v];
    const double old_v = gain_[v];
    gain_[v] = -old_v;
    spins_[v] = static_cast<std::int8_t>(-before);
    on_gain_change(v, old_v, -old_v);
    for (std::int64_t s = a.offset[v]; s < a.offset[v + 1]; ++s) {
      const Index u = a.neighbor[s];
      // The term w_uv x_u x_v of gain_u changes sign.
      const double old_u = gain_[u];
      gain_[u] = old_u - 2.0 * a.weight[s] * spins_[u] * before;
      on_gain_change(u, old_u, gain_[u]);
    }
  }
  void flip(Index v) {
    flip(v, [](Index, double, double) {});
  }

  double cut() const { return cut_; }
  double gain(Index v) const { return gain_[v]; }
  std::int8_t spin(Index v) const { return spins_[v]; }
  const Spins& spins() const { return spins_; }
  const std::vector<double>& gains() const { return gain_; }
  const Adjacency& adjacency() const { return *adjacency_; }

 private:
  const Adjacency* adjacency_;
  Spins spins_;
  std::vector<double> gain_;
  double cut_ = 0;
};

}  // namespace kspin::maxcut
