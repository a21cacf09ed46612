// kspin/tnco/tree.hpp - contraction trees: binary trees whose leaves are the network's tensors
// and whose internal nodes are pairwise contractions. Each node holds the indices its tensor
// keeps, so a local change (re-contracting a subtree, rotating a node) is costed locally:
// the nodes above it keep the same indices. Four refinements work on it:
//   - subtree reconfiguration: re-contract the top of a subtree of up to `subtree_size` nodes
//     optimally (the subset DP of optimal.hpp), node after node, while it improves;
//   - simulated annealing over rotations ((A B) C -> (A C) B or (B C) A) with Metropolis
//     acceptance on log2 F;
//   - local annealing over rotations, TreeSA's (Metropolis on the change of the two steps a
//     rotation touches, not of the whole F), sweep after sweep as the temperature falls;
//   - large-neighbourhood search: re-contract a region of `frontier_size` nodes along a
//     randomized greedy path and reconfigure it, keeping improvements (or, annealed, worse
//     regions by Metropolis acceptance); its regions may be drawn where F is (`focus`).
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/search.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace kspin::tnco {

// What ContractionTree::neighbourhood_search does at each of its steps.
struct NeighbourhoodParameters {
  Index steps = 400;                  // regions re-contracted (>= 0)
  Index frontier_size = 24;           // the region: the top frontier_size nodes of a subtree (>= 3)
  GreedyParameters greedy{1.0, 0.1};  // the randomized greedy path that re-contracts it
  Index window = 8;                   // then subtree reconfiguration of its new nodes, in [3, 12]
  // The probability that a step roots its region above a node drawn in proportion to its step's
  // cost (at most frontier_size / 2 levels up, the path down to that node inside the region),
  // where F is; else at a uniformly random internal node. In [0, 1].
  double focus = 0.0;
  // Metropolis acceptance of a worse region with probability exp(-delta / T) on log2 F (the
  // objective's value; equal-cost regions always), T falling geometrically from t_start at the
  // first step to t_end at the last; t_start = 0 keeps only improvements. t_start >= 0 finite;
  // with t_start > 0, 0 < t_end <= t_start.
  double t_start = 0.0;
  double t_end = 0.0;

  void validate() const {
    constexpr const char* where = "NeighbourhoodParameters";
    detail::validate_nested(greedy, where, "greedy");
    detail::require(steps >= 0, where, "steps must be >= 0");
    detail::require(frontier_size >= 3, where, "frontier_size must be >= 3");
    detail::require(window >= 3 && window <= 12, where, "window must lie in [3, 12]");
    detail::require(focus >= 0 && focus <= 1, where, "focus must lie in [0, 1]");
    detail::require(std::isfinite(t_start) && t_start >= 0, where, "t_start must be finite and >= 0");
    detail::require(t_start == 0 || (std::isfinite(t_end) && t_end > 0 && t_end <= t_start), where,
                    "t_end must lie in (0, t_start] when t_start > 0");
  }
};

// What ContractionTree::reconfigure does: passes over the internal nodes that re-contract the
// top `subtree_size` nodes of each subtree optimally, at most `max_passes` of them.
struct ReconfigureParameters {
  Index subtree_size = 8;  // in [2, 16] (the subset DP of optimal.hpp is exponential in it)
  int max_passes = 4;      // (>= 0)

  void validate() const {
    constexpr const char* where = "ReconfigureParameters";
    detail::require(subtree_size >= 2 && subtree_size <= 16, where, "subtree_size must lie in [2, 16]");
    detail::require(max_passes >= 0, where, "max_passes must be >= 0");
  }
};

// What ContractionTree::anneal does: `sweeps` x (internal nodes) rotation proposals with
// Metropolis acceptance on log2 F, the temperature falling geometrically from t_start to t_end
// (log2 F units); keep_best = false ends where the walk ends (a perturbation, to refine after).
struct AnnealParameters {
  double t_start = 0.3;  // 0 < t_end <= t_start, finite
  double t_end = 0.01;
  Index sweeps = 1;      // (>= 0; 0 = no annealing)
  bool keep_best = true;

  void validate() const {
    constexpr const char* where = "AnnealParameters";
    detail::require(std::isfinite(t_start) && std::isfinite(t_end) && t_start > 0 && t_end > 0 && t_end <= t_start, where,
                    "t_start and t_end must satisfy 0 < t_end <= t_start (finite)");
    detail::require(sweeps >= 0, where, "sweeps must be >= 0");
  }
};

// What ContractionTree::local_anneal does: `levels` inverse temperatures rising linearly from
// beta_start to beta_end (per log2 unit of a step's cost), `sweeps` sweeps over the tree at
// each. The defaults are TreeSA's (Kalachev, Panteleev and Yung 2021, as in Liu et al.'s
// OMEinsumContractionOrders: betas 0.01:0.05:15, 50 sweeps each); about 0.4 s on Sycamore
// m20 (on bit sets, one core of the bench machine).
struct LocalAnnealParameters {
  Index levels = 300;        // (>= 1)
  Index sweeps = 50;         // at each level (>= 0; 0 = no annealing)
  double beta_start = 0.01;  // 0 < beta_start <= beta_end, finite
  double beta_end = 15.0;
  // Proposals that make an intermediate larger than 2^max_log2_size are refused (> 0, may be
  // infinite): the width objective sets it to the tree's width, so annealing never widens it.
  double max_log2_size = std::numeric_limits<double>::infinity();
  // A soft bound instead (TreeSA's sc_target and sc_weight): a proposal whose new intermediate
  // lies above 2^width_target adds width_weight x its change of the excess (log2 units above
  // the target) to dE, so the walk may cross wide trees but pays for staying there (>= 0,
  // finite; 0 = no penalty). anneal_while_slicing (slice_finder.hpp) sets it.
  double width_target = std::numeric_limits<double>::infinity();
  double width_weight = 0.0;
  // Run on bit sets of the kept indices where the network allows it (no index on three or more
  // tensors unless open) and they take at most ContractionTree::max_bit_set_bytes (one set of
  // all indices per node: 73 KB on Sycamore m20, 200 MB on a 20000-core train); false forces the
  // general merge of sorted index lists. Both take the same walk from the same seed, to the
  // bit; the bit sets are faster (bench/README.md).
  bool bit_sets = true;

  // The inverse temperature of level `level` (0 .. levels - 1).
  double beta(Index level) const {
    return levels == 1 ? beta_end
                       : beta_start + (beta_end - beta_start) * static_cast<double>(level) / static_cast<double>(levels - 1);
  }

  void validate() const {
    constexpr const char* where = "LocalAnnealParameters";
    detail::require(levels >= 1, where, "levels must be >= 1");
    detail::require(sweeps >= 0, where, "sweeps must be >= 0");
    detail::require(std::isfinite(beta_start) && std::isfinite(beta_end) && beta_start > 0 && beta_start <= beta_end, where,
                    "beta_start and beta_end must satisfy 0 < beta_start <= beta_end (finite)");
    detail::require(!std::isnan(max_log2_size) && max_log2_size > 0, where, "max_log2_size must be > 0");
    detail::require(!std::isnan(width_target) && width_target >= 0, where, "width_target must be >= 0 (or infinite)");
    detail::require(std::isfinite(width_weight) && width_weight >= 0, where, "width_weight must be finite and >= 0");
  }
};

class ContractionTree {
 public:
  // The tree of a complete SSA path (both validated by the caller or here).
  ContractionTree(const Network& network, const SsaPath& path)
      : log2_dimensions_(log2_dimensions(network)), dimensions_(network.dimensions),
        multiplicity_(index_multiplicity(network)), is_output_(network.dimensions.size(), 0),
        leaf_count_(network.tensor_count()) {
    validate(network);
    validate_ssa_path(leaf_count_, path, "ContractionTree: path");
    for (const Index i : network.output) is_output_[static_cast<std::size_t>(i)] = 1;
    for (std::size_t i = 0; i < multiplicity_.size(); ++i)
      if (multiplicity_[i] >= 3 && is_output_[i] == 0) has_closed_hyperedge_ = true;
    const std::size_t nodes = static_cast<std::size_t>(2 * leaf_count_ - 1);
    nodes_.resize(nodes);
    for (Index t = 0; t < leaf_count_; ++t) {
      Node& leaf = nodes_[static_cast<std::size_t>(t)];
      std::vector<Index> sorted = network.tensors[static_cast<std::size_t>(t)];
      std::sort(sorted.begin(), sorted.end());
      for (const Index i : sorted) {
        // An index only on this tensor and not open is summed at its first contraction: it
        // counts in that step's product but is not kept. Keep it listed with count 1 so the
        // product sees it; keeps() decides.
        leaf.indices.push_back(i);
        leaf.counts.push_back(1);
      }
      leaf.log2_size = weight(leaf.indices);
    }
    for (std::size_t s = 0; s < path.steps.size(); ++s) {
      const Index id = leaf_count_ + static_cast<Index>(s);
      set_children(id, path.steps[s][0], path.steps[s][1]);
      recompute(id);
    }
    root_ = static_cast<Index>(nodes) - 1;
    nodes_[static_cast<std::size_t>(root_)].parent = -1;
  }

  // local_anneal uses its bit sets only up to this much memory (else the sorted index lists).
  static constexpr std::size_t max_bit_set_bytes = std::size_t{64} << 20;
  // The memory local_anneal's bit sets would take: one set of every index per node.
  std::size_t bit_set_bytes() const { return nodes_.size() * ((log2_dimensions_.size() + 63) / 64) * sizeof(std::uint64_t); }

  Index leaf_count() const { return leaf_count_; }
  Index root() const { return root_; }
  bool is_leaf(Index id) const { return id < leaf_count_; }
  Index left(Index id) const { return node(id).left; }
  Index right(Index id) const { return node(id).right; }
  Index parent(Index id) const { return node(id).parent; }
  double log2_size(Index id) const { return node(id).log2_size; }
  // log2 of the product of the dimensions of both children's indices (0 for leaves' "step").
  double log2_step_cost(Index id) const { return node(id).log2_step; }
  const std::vector<Index>& indices(Index id) const { return node(id).indices; }

  // log2 F of the whole tree.
  double log2_flops() const {
    double total = -std::numeric_limits<double>::infinity();
    for (Index id = leaf_count_; id < static_cast<Index>(nodes_.size()); ++id) total = detail::log2_add(total, log2_step_cost(id));
    return total;
  }
  double log2_width() const {
    double width = -std::numeric_limits<double>::infinity();
    for (Index id = leaf_count_; id < static_cast<Index>(nodes_.size()); ++id) width = std::max(width, log2_size(id));
    return width;
  }

  // The SSA path (children before parents, each internal node once).
  SsaPath ssa_path() const {
    SsaPath path;
    path.steps.reserve(static_cast<std::size_t>(leaf_count_ - 1));
    std::vector<Index> ssa_id(nodes_.size(), -1);
    for (Index t = 0; t < leaf_count_; ++t) ssa_id[static_cast<std::size_t>(t)] = t;
    Index next = leaf_count_;
    // Iterative post-order.
    std::vector<std::pair<Index, bool>> stack{{root_, false}};
    while (!stack.empty()) {
      auto [id, expanded] = stack.back();
      stack.pop_back();
      if (is_leaf(id)) continue;
      if (expanded) {
        path.steps.push_back({ssa_id[static_cast<std::size_t>(left(id))], ssa_id[static_cast<std::size_t>(right(id))]});
        ssa_id[static_cast<std::size_t>(id)] = next++;
      } else {
        stack.push_back({id, true});
        stack.push_back({right(id), false});
        stack.push_back({left(id), false});
      }
    }
    return path;
  }

  // Subtree reconfiguration (ReconfigureParameters, above the class): re-contracts, for every
  // internal node (largest step cost first), the top `subtree_size` nodes of its subtree
  // optimally; repeats passes while the objective improves by more than 1e-9 and at most
  // `max_passes` times, or until `stop()` is true. Returns the passes run.
  template <class Stop> int reconfigure(const ReconfigureParameters& parameters, Objective objective, Stop&& stop) {
    detail::validate_nested(parameters, "ContractionTree::reconfigure", "parameters");
    const Index subtree_size = parameters.subtree_size;
    int passes = 0;
    double before = objective_value(objective);
    for (; passes < parameters.max_passes; ++passes) {
      std::vector<Index> order;
      for (Index id = leaf_count_; id < static_cast<Index>(nodes_.size()); ++id) order.push_back(id);
      std::sort(order.begin(), order.end(), [&](Index a, Index b) { return log2_step_cost(a) > log2_step_cost(b); });
      for (const Index id : order) {
        if (stop()) return passes + 1;
        reconfigure_at(id, subtree_size, objective);
      }
      const double after = objective_value(objective);
      if (!(after < before - 1e-9)) {
        ++passes;
        break;
      }
      before = after;
    }
    return passes;
  }

  // Simulated annealing over rotations (AnnealParameters, above the class): `sweeps` x (internal
  // nodes) proposals, the temperature falling geometrically from t_start to t_end (in log2 F
  // units); keeps the best tree seen, or with keep_best = false ends where the walk ends.
  template <class Stop> void anneal(Rng& rng, const AnnealParameters& parameters, Objective objective, Stop&& stop) {
    detail::validate_nested(parameters, "ContractionTree::anneal", "parameters");
    const auto [t_start, t_end, sweeps, keep_best] = parameters;
    const Index internal = leaf_count_ - 1;
    if (internal < 2 || sweeps < 1) return;
    const std::int64_t proposals = static_cast<std::int64_t>(sweeps) * internal;
    // F as a double relative to 2^offset: changes are local sums and differences.
    const double offset = log2_flops();
    double flops = 0;
    for (Index id = leaf_count_; id < static_cast<Index>(nodes_.size()); ++id) flops += std::exp2(log2_step_cost(id) - offset);
    double best = current_score(objective, flops, offset);
    std::vector<Node> best_nodes = nodes_;
    const double ratio = std::log(t_end / t_start);
    for (std::int64_t p = 0; p < proposals; ++p) {
      if ((p & 255) == 0 && stop()) break;
      const double temperature = t_start * std::exp(ratio * static_cast<double>(p) / static_cast<double>(proposals));
      // A random internal node P with an internal child L = (A B); the sibling C.
      const Index top = leaf_count_ + static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(internal)));
      const bool left_child = (rng() >> 63) != 0;
      const Index l = left_child ? left(top) : right(top);
      const Index c = left_child ? right(top) : left(top);
      if (is_leaf(l)) continue;
      const bool swap_first = (rng() >> 63) != 0;
      const Index moved = swap_first ? left(l) : right(l);   // goes up, becomes P's child
      const Index stays = swap_first ? right(l) : left(l);   // joins C under L
      const double old_terms = std::exp2(log2_step_cost(l) - offset) + std::exp2(log2_step_cost(top) - offset);
      const double old_width = std::max(log2_size(l), log2_size(top));
      const Node saved_l = node(l);
      const Node saved_top = node(top);
      set_children(l, stays, c);
      recompute(l);
      set_children(top, l, moved);
      recompute(top);
      const double new_terms = std::exp2(log2_step_cost(l) - offset) + std::exp2(log2_step_cost(top) - offset);
      const double new_flops = flops - old_terms + new_terms;
      double delta;
      if (objective == Objective::flops) {
        delta = std::log2(std::max(new_flops, 1e-300)) - std::log2(std::max(flops, 1e-300));
      } else {
        delta = std::max(log2_size(l), log2_size(top)) - old_width;
        if (delta == 0) delta = 1e-3 * (std::log2(std::max(new_flops, 1e-300)) - std::log2(std::max(flops, 1e-300)));
      }
      if (delta <= 0 || uniform01(rng) < std::exp(-delta / temperature)) {
        flops = new_flops;
        const double score = current_score(objective, flops, offset);
        if (keep_best && score < best - 1e-12) {
          best = score;
          best_nodes = nodes_;
        }
      } else {  // undo
        nodes_[static_cast<std::size_t>(l)] = saved_l;
        nodes_[static_cast<std::size_t>(top)] = saved_top;
        nodes_[static_cast<std::size_t>(stays)].parent = l;
        nodes_[static_cast<std::size_t>(moved)].parent = l;
        nodes_[static_cast<std::size_t>(c)].parent = top;
      }
    }
    if (keep_best) nodes_ = std::move(best_nodes);
  }

  // Local annealing over rotations, as TreeSA (LocalAnnealParameters, above the class): each
  // sweep visits every internal node P = (X, Y) depth-first and proposes one rotation at it,
  // (a b) Y -> (a Y) b or (b Y) a on an internal child X = (a b), accepted with probability
  // min(1, exp(-beta dE)) on the *local* change dE: log2 of the sum of the two step costs the
  // rotation changes (P's and X's). Unlike the whole F's change, which is nil for a step far
  // below the largest, this rewards every cheaper step, so the tree keeps improving below its
  // bottleneck. A proposal that makes an intermediate larger than 2^max_log2_size is refused.
  // Ends where the walk ends (at beta_end, close to a descent); refine after. Returns the
  // accepted proposals.
  template <class Stop> std::int64_t local_anneal(Rng& rng, const LocalAnnealParameters& parameters, Stop&& stop) {
    detail::validate_nested(parameters, "ContractionTree::local_anneal", "parameters");
    if (leaf_count_ < 3 || parameters.sweeps == 0) return 0;
    if (parameters.bit_sets && !has_closed_hyperedge_ && bit_set_bytes() <= max_bit_set_bytes) {
      BitSets sets(*this);
      const std::int64_t accepted = anneal_rotations(rng, parameters, stop, sets);
      sets.finish();
      return accepted;
    }
    ListSets sets{*this, {}, {}};
    return anneal_rotations(rng, parameters, stop, sets);
  }

  // Large-neighbourhood search (NeighbourhoodParameters, above the class): `steps` times, take
  // the top `frontier_size` nodes of the subtree of an internal node (expanding a random
  // internal frontier node at a time), re-contract them along a randomized greedy path,
  // reconfigure the new nodes with `window`, and keep the change when log2 F (or the width, then
  // F) improves, or by Metropolis acceptance while the temperature is above 0. Ends at the best
  // tree seen. Returns the number of steps that improved on the best tree so far.
  template <class Stop> Index neighbourhood_search(Rng& rng, const NeighbourhoodParameters& parameters, Objective objective, Stop&& stop) {
    detail::validate_nested(parameters, "ContractionTree::neighbourhood_search", "parameters");
    const Index internal_count = leaf_count_ - 1;
    if (internal_count < 2) return 0;
    const bool metropolis = parameters.t_start > 0;
    const double ratio = metropolis ? std::log(parameters.t_end / parameters.t_start) : 0.0;
    double current = objective_value(objective);
    double best = current;
    std::vector<Node> best_nodes;  // the best tree seen when the walk has left it
    bool away = false;             // nodes_ is not the best tree seen
    Index improvements = 0;
    std::vector<double> cumulative;
    for (Index step = 0; step < parameters.steps && !stop(); ++step) {
      Index id;
      std::vector<Index> path_down;  // focused: the nodes from the region's root down to the drawn one
      if (parameters.focus > 0 && uniform01(rng) < parameters.focus) {
        // A node drawn in proportion to its step's cost, and an ancestor of it at most
        // frontier_size / 2 levels up as the region's root.
        cumulative.clear();
        const double top = log2_flops();
        double sum = 0;
        for (Index n = leaf_count_; n < static_cast<Index>(nodes_.size()); ++n) cumulative.push_back(sum += std::exp2(log2_step_cost(n) - top));
        const double u = uniform01(rng) * sum;
        const auto found = std::upper_bound(cumulative.begin(), cumulative.end(), u);
        Index drawn = leaf_count_ + static_cast<Index>(std::min<std::ptrdiff_t>(found - cumulative.begin(), internal_count - 1));
        const Index height = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(parameters.frontier_size / 2 + 1)));
        path_down.push_back(drawn);
        for (Index h = 0; h < height && parent(drawn) >= 0; ++h) path_down.push_back(drawn = parent(drawn));
        std::reverse(path_down.begin(), path_down.end());
        id = drawn;
      } else {
        id = leaf_count_ + static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(internal_count)));
      }
      std::vector<Index> frontier{left(id), right(id)};
      std::vector<Index> internal{id};
      // A focused region first takes the path down to the drawn node, then grows at random.
      for (std::size_t k = 1; k < path_down.size() && static_cast<Index>(frontier.size()) < parameters.frontier_size; ++k) {
        const auto at = std::find(frontier.begin(), frontier.end(), path_down[k]);
        frontier.erase(at);
        frontier.push_back(left(path_down[k]));
        frontier.push_back(right(path_down[k]));
        internal.push_back(path_down[k]);
      }
      while (static_cast<Index>(frontier.size()) < parameters.frontier_size) {
        std::vector<std::size_t> expandable;
        for (std::size_t f = 0; f < frontier.size(); ++f)
          if (!is_leaf(frontier[f])) expandable.push_back(f);
        if (expandable.empty()) break;
        const std::size_t pick = expandable[uniform_index(rng, expandable.size())];
        const Index expanded = frontier[pick];
        frontier.erase(frontier.begin() + static_cast<std::ptrdiff_t>(pick));
        frontier.push_back(left(expanded));
        frontier.push_back(right(expanded));
        internal.push_back(expanded);
      }
      if (frontier.size() < 3) continue;
      // The frontier as a network of its own: its tensors' indices, the root's as outputs.
      Network local_network;
      std::vector<Index> renamed(dimensions_.size(), -1);
      auto local_index = [&](Index i) {
        if (renamed[static_cast<std::size_t>(i)] < 0) {
          renamed[static_cast<std::size_t>(i)] = local_network.index_count();
          local_network.dimensions.push_back(dimensions_[static_cast<std::size_t>(i)]);
        }
        return renamed[static_cast<std::size_t>(i)];
      };
      for (const Index f : frontier) {
        std::vector<Index> tensor;
        for (const Index i : node(f).indices) tensor.push_back(local_index(i));
        local_network.tensors.push_back(std::move(tensor));
      }
      for (const Index i : node(id).indices) local_network.output.push_back(local_index(i));
      const SsaPath local = greedy_path(local_network, parameters.greedy, rng);
      journal_.start(nodes_.size());
      std::vector<Index> ids(frontier.begin(), frontier.end());
      std::vector<Index> reuse(internal.begin() + 1, internal.end());
      for (std::size_t s = 0; s < local.steps.size(); ++s) {
        const Index target = s + 1 == local.steps.size() ? id : reuse[s];
        set_children(target, ids[static_cast<std::size_t>(local.steps[s][0])], ids[static_cast<std::size_t>(local.steps[s][1])]);
        recompute(target);
        ids.push_back(target);
      }
      std::sort(internal.begin(), internal.end(), [&](Index a, Index b) { return log2_step_cost(a) > log2_step_cost(b); });
      for (const Index n : internal) reconfigure_at(n, parameters.window, objective);
      const double after = objective_value(objective);
      bool accept = after < current - 1e-9;
      if (!accept && metropolis) {
        const double temperature =
            parameters.t_start * std::exp(ratio * static_cast<double>(step) / static_cast<double>(std::max<Index>(1, parameters.steps - 1)));
        // Equal-cost changes are taken too: they move along the plateaus that unit dimensions make.
        accept = after <= current + 1e-9 || uniform01(rng) < std::exp(-(after - current) / temperature);
      }
      if (!accept) {
        journal_.undo(nodes_);
        continue;
      }
      if (after < best - 1e-9) {
        ++improvements;
        best = after;
        away = false;
      } else if (!away) {
        best_nodes = nodes_;  // the tree before this step was the best one
        journal_.undo(best_nodes);
        away = true;
      }
      journal_.stop();
      current = after;
    }
    if (away) nodes_ = std::move(best_nodes);
    return improvements;
  }

 private:
  // local_anneal's walk over a representation of the tree, `Sets`: left(id), right(id) and
  // step(id) (log2 cost) of its nodes; merge(a, b) puts the kept indices of a node with children
  // a and b into its scratch and returns that step's log2 cost; scratch_weight() is their log2
  // size; with_scratch(m) is the log2 cost of the step joining the scratch with m;
  // rotate(top, x, stays, y, moved, x_step, top_step) makes x = (stays, y) and top = (x, moved).
  template <class Stop, class Sets>
  std::int64_t anneal_rotations(Rng& rng, const LocalAnnealParameters& parameters, Stop&& stop, Sets& sets) {
    std::int64_t accepted = 0;
    std::vector<Index> order, stack;
    const bool limited = parameters.max_log2_size < std::numeric_limits<double>::infinity();
    const bool penalized = parameters.width_weight > 0 && parameters.width_target < std::numeric_limits<double>::infinity();
    const auto excess = [&](double log2_size) { return std::max(0.0, log2_size - parameters.width_target); };
    for (Index level = 0; level < parameters.levels; ++level) {
      const double beta = parameters.beta(level);
      for (Index sweep = 0; sweep < parameters.sweeps; ++sweep) {
        if (stop()) return accepted;
        internal_depth_first(sets, order, stack);
        for (const Index top : order) {
          const bool left_internal = !is_leaf(sets.left(top)), right_internal = !is_leaf(sets.right(top));
          if (!left_internal && !right_internal) continue;
          const bool use_left = left_internal && (!right_internal || (rng() >> 63) != 0);
          const Index x = use_left ? sets.left(top) : sets.right(top);
          const Index y = use_left ? sets.right(top) : sets.left(top);
          const bool first_moves = (rng() >> 63) != 0;
          const Index moved = first_moves ? sets.left(x) : sets.right(x);  // goes up to P
          const Index stays = first_moves ? sets.right(x) : sets.left(x);  // joins y in the new X
          const double new_x_step = sets.merge(stays, y);
          if (limited && sets.scratch_weight() > parameters.max_log2_size) continue;
          const double new_top_step = sets.with_scratch(moved);
          double delta = detail::log2_add(new_top_step, new_x_step) - detail::log2_add(sets.step(top), sets.step(x));
          // Only X's intermediate changes (P keeps its leaves, so its result).
          if (penalized) delta += parameters.width_weight * (excess(sets.scratch_weight()) - excess(sets.size(x)));
          if (delta <= 0 || uniform01(rng) < std::exp(-beta * delta)) {
            sets.rotate(top, x, stays, y, moved, new_x_step, new_top_step);
            ++accepted;
          }
        }
      }
    }
    return accepted;
  }

  // The nodes themselves, with their sorted index lists and counts (any network).
  struct ListSets {
    ContractionTree& tree;
    std::vector<Index> indices, counts;  // the scratch
    Index left(Index id) const { return tree.left(id); }
    Index right(Index id) const { return tree.right(id); }
    double step(Index id) const { return tree.log2_step_cost(id); }
    double size(Index id) const { return tree.log2_size(id); }
    double merge(Index a, Index b) { return tree.merge_into(tree.node(a), tree.node(b), indices, counts); }
    double scratch_weight() const { return tree.weight(indices); }
    double with_scratch(Index m) const { return tree.union_weight(indices, tree.node(m).indices); }
    void rotate(Index top, Index x, Index stays, Index y, Index moved, double, double) {
      tree.set_children(x, stays, y);
      tree.recompute(x);
      tree.set_children(top, x, moved);
      tree.recompute(top);
    }
  };

  // Bit sets of the kept indices, where no closed index is on three or more tensors: a pair's
  // kept indices are those on one side only of the closed pairs, plus the open ones of either
  // side. The walk runs on compact copies of the structure and the step costs; finish() writes
  // the structure back and recomputes the nodes' index lists.
  class BitSets {
   public:
    explicit BitSets(ContractionTree& tree)
        : tree_(tree), words_((tree.log2_dimensions_.size() + 63) / 64), sets_(tree.nodes_.size() * words_, 0),
          pair_mask_(words_, 0), open_mask_(words_, 0), scratch_(words_), left_(tree.nodes_.size()), right_(tree.nodes_.size()),
          parent_(tree.nodes_.size()), step_(tree.nodes_.size()) {
      for (std::size_t i = 0; i < tree.log2_dimensions_.size(); ++i) {
        if (tree.is_output_[i] != 0) open_mask_[i / 64] |= bit(i);
        else if (tree.multiplicity_[i] == 2) pair_mask_[i / 64] |= bit(i);
      }
      // Equal power-of-two dimensions (Sycamore's 2), and dimensions of 1 (sliced indices): a
      // weight is the count of the weighted bits times one integer log2 dimension, the same
      // double as the lists' sum; else the bits' weights are summed in index order, as the
      // lists sum them.
      weighted_mask_.assign(words_, 0);
      for (const double w : tree.log2_dimensions_)
        if (w != 0) {
          unit_ = w;
          break;
        }
      uniform_ = unit_ == std::floor(unit_);
      for (std::size_t i = 0; i < tree.log2_dimensions_.size(); ++i) {
        const double w = tree.log2_dimensions_[i];
        uniform_ = uniform_ && (w == unit_ || w == 0);
        if (w != 0) weighted_mask_[i / 64] |= bit(i);
      }
      for (std::size_t id = 0; id < tree.nodes_.size(); ++id)
        for (const Index i : tree.nodes_[id].indices) set_of(static_cast<Index>(id))[static_cast<std::size_t>(i) / 64] |= bit(static_cast<std::size_t>(i));
      for (std::size_t id = 0; id < tree.nodes_.size(); ++id) {
        left_[id] = tree.nodes_[id].left;
        right_[id] = tree.nodes_[id].right;
        parent_[id] = tree.nodes_[id].parent;
        step_[id] = tree.nodes_[id].log2_step;
      }
    }
    Index left(Index id) const { return left_[static_cast<std::size_t>(id)]; }
    Index right(Index id) const { return right_[static_cast<std::size_t>(id)]; }
    double step(Index id) const { return step_[static_cast<std::size_t>(id)]; }
    double merge(Index a, Index b) {
      a_ = set_of(a);
      b_ = set_of(b);
      for (std::size_t w = 0; w < words_; ++w) scratch_[w] = ((a_[w] ^ b_[w]) & pair_mask_[w]) | ((a_[w] | b_[w]) & open_mask_[w]);
      return weight([&](std::size_t w) { return a_[w] | b_[w]; });
    }
    double scratch_weight() const { return weight([&](std::size_t w) { return scratch_[w]; }); }
    double size(Index id) const {
      const std::uint64_t* set = set_of(id);
      return weight([&](std::size_t w) { return set[w]; });
    }
    double with_scratch(Index m) const {
      const std::uint64_t* other = set_of(m);
      return weight([&](std::size_t w) { return scratch_[w] | other[w]; });
    }
    void rotate(Index top, Index x, Index stays, Index y, Index moved, double x_step, double top_step) {
      std::copy(scratch_.begin(), scratch_.end(), set_of(x));
      const auto at = [](Index id) { return static_cast<std::size_t>(id); };
      left_[at(x)] = stays;
      right_[at(x)] = y;
      parent_[at(stays)] = parent_[at(y)] = x;
      left_[at(top)] = x;
      right_[at(top)] = moved;
      parent_[at(moved)] = top;
      step_[at(x)] = x_step;
      step_[at(top)] = top_step;
    }
    // The structure back into the nodes, and each internal node's index lists and size from
    // its children's, children first.
    void finish() {
      for (std::size_t id = 0; id < tree_.nodes_.size(); ++id) {
        tree_.nodes_[id].left = left_[id];
        tree_.nodes_[id].right = right_[id];
        tree_.nodes_[id].parent = parent_[id];
      }
      std::vector<Index> order, stack;
      tree_.internal_depth_first(*this, order, stack);
      for (auto it = order.rbegin(); it != order.rend(); ++it) tree_.recompute(*it);
    }

   private:
    static std::uint64_t bit(std::size_t i) { return std::uint64_t{1} << (i % 64); }
    std::uint64_t* set_of(Index id) { return sets_.data() + static_cast<std::size_t>(id) * words_; }
    const std::uint64_t* set_of(Index id) const { return sets_.data() + static_cast<std::size_t>(id) * words_; }
    template <class WordAt> double weight(WordAt&& word_at) const {
      if (uniform_) {
        int bits = 0;
        for (std::size_t w = 0; w < words_; ++w) bits += detail::bit_count(word_at(w) & weighted_mask_[w]);
        return unit_ * bits;
      }
      double total = 0;
      for (std::size_t w = 0; w < words_; ++w)
        for (std::uint64_t x = word_at(w); x != 0; x &= x - 1)
          total += tree_.log2_dimensions_[w * 64 + static_cast<std::size_t>(std::countr_zero(x))];
      return total;
    }

    ContractionTree& tree_;
    std::size_t words_;
    std::vector<std::uint64_t> sets_, pair_mask_, open_mask_, scratch_, weighted_mask_;
    std::vector<Index> left_, right_, parent_;
    std::vector<double> step_;
    const std::uint64_t* a_ = nullptr;
    const std::uint64_t* b_ = nullptr;
    double unit_ = 0;
    bool uniform_ = true;
  };

  // The internal nodes in depth-first order from the root, each before its children (left
  // subtree first); a rotation at a node keeps its and its ancestors' leaf sets.
  // `structure` gives left(id) and right(id): the tree itself or local_anneal's copy of it.
  template <class Structure>
  void internal_depth_first(const Structure& structure, std::vector<Index>& order, std::vector<Index>& stack) const {
    // Written by position (the sizes are known: leaf_count_ - 1 internal nodes, a stack of at
    // most leaf_count_ + 1), as merge_into, for the same reason.
    order.resize(static_cast<std::size_t>(leaf_count_ > 0 ? leaf_count_ - 1 : 0));
    stack.resize(static_cast<std::size_t>(leaf_count_) + 1);
    std::size_t ordered = 0, depth = 0;
    stack[depth++] = root_;
    while (depth > 0) {
      const Index id = stack[--depth];
      if (is_leaf(id)) continue;
      order[ordered++] = id;
      stack[depth++] = structure.right(id);
      stack[depth++] = structure.left(id);
    }
    order.resize(ordered);
  }

  struct Node {
    Index left = -1, right = -1, parent = -1;
    std::vector<Index> indices;  // kept (for leaves: all of the tensor's indices)
    std::vector<Index> counts;   // leaves under the node that carry each index
    double log2_size = 0;
    double log2_step = -std::numeric_limits<double>::infinity();
  };

  bool has_closed_hyperedge_ = false;  // a closed index on three or more tensors


  const Node& node(Index id) const { return nodes_[static_cast<std::size_t>(id)]; }
  Node& node(Index id) { return nodes_[static_cast<std::size_t>(id)]; }

  double weight(const std::vector<Index>& list) const {
    double total = 0;
    for (const Index i : list) total += log2_dimensions_[static_cast<std::size_t>(i)];
    return total;
  }
  bool kept(Index index, Index count) const {
    return is_output_[static_cast<std::size_t>(index)] != 0 || count < multiplicity_[static_cast<std::size_t>(index)];
  }

  // What a neighbourhood step changed, to undo it: each node as it was before the step first
  // wrote it (set_children and recompute write every node a step changes).
  class Journal {
   public:
    void start(std::size_t nodes) {
      active_ = true;
      seen_.resize(nodes, 0);
    }
    void remember(Index id, const Node& before) {
      if (!active_ || seen_[static_cast<std::size_t>(id)]) return;
      seen_[static_cast<std::size_t>(id)] = 1;
      entries_.emplace_back(id, before);
    }
    void undo(std::vector<Node>& nodes) {
      for (auto& [id, before] : entries_) nodes[static_cast<std::size_t>(id)] = before;
      stop();
    }
    void stop() {
      for (const auto& entry : entries_) seen_[static_cast<std::size_t>(entry.first)] = 0;
      entries_.clear();
      active_ = false;
    }

   private:
    bool active_ = false;
    std::vector<char> seen_;
    std::vector<std::pair<Index, Node>> entries_;
  };

  void set_children(Index id, Index a, Index b) {
    journal_.remember(id, node(id));
    journal_.remember(a, node(a));
    journal_.remember(b, node(b));
    node(id).left = a;
    node(id).right = b;
    node(a).parent = id;
    node(b).parent = id;
  }

  // The node's kept indices, size and step cost from its children's.
  void recompute(Index id) {
    journal_.remember(id, node(id));
    Node& x = node(id);
    x.log2_step = merge_into(node(x.left), node(x.right), x.indices, x.counts);
    x.log2_size = weight(x.indices);
  }

  // The kept indices and counts of a node whose children are a and b (into the scratch
  // vectors); returns that step's log2 cost.
  double merge_into(const Node& a, const Node& b, std::vector<Index>& kept_indices, std::vector<Index>& kept_counts) const {
    // Written through pointers into vectors sized for the worst case, then cut to length: the
    // annealing calls this for every proposal, and push_back's capacity checks cost a fifth of
    // its time on Sycamore m20 (bench/README.md).
    const std::size_t a_size = a.indices.size(), b_size = b.indices.size();
    kept_indices.resize(a_size + b_size);
    kept_counts.resize(a_size + b_size);
    Index* out_index = kept_indices.data();
    Index* out_count = kept_counts.data();
    const Index* ai = a.indices.data();
    const Index* ac = a.counts.data();
    const Index* bi = b.indices.data();
    const Index* bc = b.counts.data();
    double step = 0;
    std::size_t i = 0, j = 0, kept_count = 0;
    auto take = [&](Index index, Index count) {
      step += log2_dimensions_[static_cast<std::size_t>(index)];
      if (kept(index, count)) {
        out_index[kept_count] = index;
        out_count[kept_count] = count;
        ++kept_count;
      }
    };
    while (i < a_size || j < b_size) {
      if (j == b_size || (i < a_size && ai[i] < bi[j])) {
        take(ai[i], ac[i]);
        ++i;
      } else if (i == a_size || bi[j] < ai[i]) {
        take(bi[j], bc[j]);
        ++j;
      } else {
        take(ai[i], ac[i] + bc[j]);
        ++i;
        ++j;
      }
    }
    kept_indices.resize(kept_count);
    kept_counts.resize(kept_count);
    return step;
  }
  // log2 of the product of the dimensions of the union of two sorted index lists.
  double union_weight(const std::vector<Index>& a, const std::vector<Index>& b) const {
    double total = 0;
    std::size_t i = 0, j = 0;
    while (i < a.size() || j < b.size()) {
      Index index;
      if (j == b.size() || (i < a.size() && a[i] < b[j])) index = a[i++];
      else if (i == a.size() || b[j] < a[i]) index = b[j++];
      else { index = a[i++]; ++j; }
      total += log2_dimensions_[static_cast<std::size_t>(index)];
    }
    return total;
  }

  double objective_value(Objective objective) const {
    return objective == Objective::flops ? log2_flops() : log2_width() * 1e6 + log2_flops();
  }
  double current_score(Objective objective, double flops, double offset) const {
    const double log2f = std::log2(std::max(flops, 1e-300)) + offset;
    return objective == Objective::flops ? log2f : log2_width() * 1e6 + log2f;
  }

  // The top subtree_size nodes under `id` (expanding the largest internal frontier node first),
  // re-contracted optimally when that is cheaper.
  void reconfigure_at(Index id, Index subtree_size, Objective objective) {
    if (is_leaf(id)) return;
    std::vector<Index> frontier{left(id), right(id)};
    std::vector<Index> internal{id};
    while (static_cast<Index>(frontier.size()) < subtree_size) {
      Index pick = -1;
      for (std::size_t f = 0; f < frontier.size(); ++f)
        if (!is_leaf(frontier[f]) && (pick < 0 || log2_step_cost(frontier[f]) > log2_step_cost(frontier[static_cast<std::size_t>(pick)])))
          pick = static_cast<Index>(f);
      if (pick < 0) break;
      const Index expanded = frontier[static_cast<std::size_t>(pick)];
      frontier.erase(frontier.begin() + pick);
      frontier.push_back(left(expanded));
      frontier.push_back(right(expanded));
      internal.push_back(expanded);
    }
    if (frontier.size() < 3) return;
    // Current cost of the internal nodes of the subtree.
    double old_cost = -std::numeric_limits<double>::infinity(), old_width = -std::numeric_limits<double>::infinity();
    for (const Index n : internal) {
      old_cost = detail::log2_add(old_cost, log2_step_cost(n));
      old_width = std::max(old_width, log2_size(n));
    }
    std::vector<const std::vector<Index>*> leaves;
    for (const Index f : frontier) leaves.push_back(&node(f).indices);
    // The subproblem's external indices: those the subtree's root keeps.
    const SsaPath local = detail::optimal_subtree(leaves, node(id).indices, log2_dimensions_, objective);
    // Keep the nodes that change (the internal ones and the frontier's parent links) to undo.
    std::vector<Node> saved;
    saved.reserve(internal.size());
    for (const Index n : internal) saved.push_back(node(n));
    std::vector<Index> saved_parents;
    for (const Index f : frontier) saved_parents.push_back(parent(f));
    std::vector<Index> ids(frontier.begin(), frontier.end());
    // Reuse the internal node ids; the last step must be `id` itself (the subtree's root).
    std::vector<Index> reuse(internal.begin() + 1, internal.end());
    for (std::size_t s = 0; s < local.steps.size(); ++s) {
      const bool last = s + 1 == local.steps.size();
      const Index target = last ? id : reuse[s];
      set_children(target, ids[static_cast<std::size_t>(local.steps[s][0])], ids[static_cast<std::size_t>(local.steps[s][1])]);
      recompute(target);
      ids.push_back(target);
    }
    double new_cost = -std::numeric_limits<double>::infinity(), new_width = -std::numeric_limits<double>::infinity();
    for (const Index n : internal) {
      new_cost = detail::log2_add(new_cost, log2_step_cost(n));
      new_width = std::max(new_width, log2_size(n));
    }
    const bool improves = objective == Objective::flops
                              ? new_cost < old_cost - 1e-12
                              : (new_width < old_width - 1e-12 || (new_width <= old_width + 1e-12 && new_cost < old_cost - 1e-12));
    if (!improves) {
      for (std::size_t k = 0; k < internal.size(); ++k) node(internal[k]) = std::move(saved[k]);
      for (std::size_t k = 0; k < frontier.size(); ++k) node(frontier[k]).parent = saved_parents[k];
    }
  }

  std::vector<double> log2_dimensions_;
  std::vector<std::int64_t> dimensions_;
  std::vector<Index> multiplicity_;
  std::vector<char> is_output_;
  Index leaf_count_;
  Index root_ = 0;
  std::vector<Node> nodes_;
  Journal journal_;
};

}  // namespace kspin::tnco
