// kspin/tnco/partition.hpp - the partition search: a contraction tree read off a recursive
// balanced bisection of the tensor graph, refined, with its knobs hyper-optimized over trials.
//
// One trial:
//   1. Bisect the tensors recursively until a part has at most `leaf_size` tensors. Each
//      bisection is a balanced min-cut (bisection.hpp) of the graph whose vertices are the
//      part's tensors and whose edges are their shared indices, weighted by log2 of the
//      dimension (an index on k tensors adds w/(k-1) to each pair).
//   2. Contract each final part optimally (subset DP) when it is small, greedily otherwise; the
//      tree joins the parts as the bisection nested them.
//   3. Optionally anneal the tree locally over rotations (TreeSA's schedule, tree.hpp), then
//      re-contract every subtree of up to `subtree_size` nodes optimally.
// A trial may instead start from a randomized greedy path (TreeBuilder::greedy) and refine that.
// The knobs (PartitionKnobs: builder, imbalance, leaf size, balance weight, start kind, greedy
// costmod and temperature, reconfiguration window, local annealing or not) are drawn per trial:
// uniformly at first, then mostly around the best trials so far, in generations of trials whose
// draws depend only on earlier generations, so that a trial limit gives the same result for
// every thread count. Every generation after the first also polishes the best tree so far with
// a wider window; in the second half of the budget most trials start from the best tree
// instead: half of them anneal it locally again from a warm temperature, the others search its
// large neighbourhoods (re-contract a random region along a randomized greedy path, refine it,
// keep it when cheaper; optionally with regions drawn where F is and Metropolis acceptance, both
// off by default).
#pragma once

#include "kspin/core/graph.hpp"
#include "kspin/core/random.hpp"
#include "kspin/tnco/bisection.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/search.hpp"
#include "kspin/tnco/tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string_view>
#include <tuple>
#include <vector>

namespace kspin::tnco {

// ---------------------------------------------------------------- one partition tree
// Where a trial's first tree comes from.
enum class TreeBuilder {
  bisection,  // the recursive balanced bisection (bisection.hpp)
  greedy,     // a randomized greedy path (greedy.hpp) with the trial's costmod and temperature
};

inline std::string_view to_string(TreeBuilder builder) { return builder == TreeBuilder::bisection ? "bisection" : "greedy"; }

struct PartitionTrialParameters {
  TreeBuilder builder = TreeBuilder::bisection;
  BisectionParameters bisection{};
  GreedyParameters greedy{1.0, 0.1};  // for TreeBuilder::greedy
  Index leaf_size = 8;           // parts of at most this many tensors are not bisected (>= 2)
  // Weight of a part's outside legs in its bisection (BisectionGraph::pull), in [0, 1]: 0 is the
  // plain balanced min-cut; 1 makes side 1 the piece whose own tensor is smallest.
  double outside_weight = 0.0;
  Index optimal_leaf_size = 10;  // parts up to this size are contracted by the subset DP, larger ones greedily
  Index subtree_size = 8;        // subtree reconfiguration window (0 = none; else 3..12)
  int reconfigure_passes = 4;    // (>= 0)
  // Local annealing (ContractionTree::local_anneal, TreeSA's) of the first tree, before the
  // reconfiguration; sweeps = 0 (the default here) = none.
  LocalAnnealParameters local_anneal{.sweeps = 0};
  Index anneal_sweeps = 0;       // simulated annealing sweeps over the tree (0 = none)
  double anneal_t_start = 0.3;   // log2 F units (> 0)
  double anneal_t_end = 0.01;    // (> 0, <= t_start)

  void validate() const {
    constexpr const char* where = "PartitionTrialParameters";
    detail::validate_nested(bisection, where, "bisection");
    detail::validate_nested(greedy, where, "greedy");
    detail::require(leaf_size >= 2, where, "leaf_size must be >= 2");
    detail::require(outside_weight >= 0 && outside_weight <= 1, where, "outside_weight must lie in [0, 1]");
    detail::require(optimal_leaf_size >= 1 && optimal_leaf_size <= 14, where, "optimal_leaf_size must lie in [1, 14]");
    detail::require(subtree_size == 0 || (subtree_size >= 3 && subtree_size <= 12), where,
                    "subtree_size must be 0 or lie in [3, 12]");
    detail::require(reconfigure_passes >= 0, where, "reconfigure_passes must be >= 0");
    detail::validate_nested(local_anneal, where, "local_anneal");
    detail::require(anneal_sweeps >= 0, where, "anneal_sweeps must be >= 0");
    detail::require(std::isfinite(anneal_t_start) && anneal_t_start > 0, where, "anneal_t_start must be finite and > 0");
    detail::require(std::isfinite(anneal_t_end) && anneal_t_end > 0 && anneal_t_end <= anneal_t_start, where,
                    "anneal_t_end must lie in (0, anneal_t_start]");
  }
};

namespace detail {

// Builds the SSA path of one partition trial.
class PartitionBuilder {
 public:
  PartitionBuilder(const Network& network, const PartitionTrialParameters& parameters, Rng& rng)
      : network_(network), parameters_(parameters), rng_(rng), log2_dimensions_(log2_dimensions(network)),
        multiplicity_(index_multiplicity(network)), is_output_(network.dimensions.size(), 0),
        carriers_(network.dimensions.size()), local_(static_cast<std::size_t>(network.tensor_count()), -1),
        count_in_part_(network.dimensions.size(), 0), next_id_(network.tensor_count()) {
    for (const Index i : network.output) is_output_[static_cast<std::size_t>(i)] = 1;
    for (Index t = 0; t < network.tensor_count(); ++t) {
      std::vector<Index> sorted = network.tensors[static_cast<std::size_t>(t)];
      std::sort(sorted.begin(), sorted.end());
      sorted_.push_back(std::move(sorted));
      for (const Index i : network.tensors[static_cast<std::size_t>(t)]) carriers_[static_cast<std::size_t>(i)].push_back(t);
    }
  }

  SsaPath build() {
    std::vector<Index> all(static_cast<std::size_t>(network_.tensor_count()));
    for (Index t = 0; t < network_.tensor_count(); ++t) all[static_cast<std::size_t>(t)] = t;
    build_part(all);
    return std::move(path_);
  }

 private:
  Index build_part(const std::vector<Index>& part) {
    if (part.size() == 1) return part[0];
    if (static_cast<Index>(part.size()) <= parameters_.leaf_size) return contract_leaf_part(part);
    const BisectionGraph graph = part_graph(part);
    const std::vector<char> side = balanced_bisection(graph, parameters_.bisection, rng_);
    std::vector<Index> a, b;
    for (std::size_t v = 0; v < part.size(); ++v) (side[v] ? b : a).push_back(part[v]);
    if (a.empty() || b.empty()) return contract_leaf_part(part);
    const Index left = build_part(a);
    const Index right = build_part(b);
    return emit(left, right);
  }

  Index emit(Index a, Index b) {
    path_.steps.push_back({a, b});
    return next_id_++;
  }

  // The indices of `part` that leave it: open, or carried by a tensor outside.
  std::vector<Index> external_indices(const std::vector<Index>& part) {
    std::vector<Index> touched;
    for (const Index t : part)
      for (const Index i : sorted_[static_cast<std::size_t>(t)]) {
        if (count_in_part_[static_cast<std::size_t>(i)]++ == 0) touched.push_back(i);
      }
    std::vector<Index> external;
    for (const Index i : touched) {
      if (is_output_[static_cast<std::size_t>(i)] || count_in_part_[static_cast<std::size_t>(i)] < multiplicity_[static_cast<std::size_t>(i)])
        external.push_back(i);
      count_in_part_[static_cast<std::size_t>(i)] = 0;
    }
    std::sort(external.begin(), external.end());
    return external;
  }

  Index contract_leaf_part(const std::vector<Index>& part) {
    const std::vector<Index> external = external_indices(part);
    SsaPath local;
    if (static_cast<Index>(part.size()) <= parameters_.optimal_leaf_size) {
      std::vector<const std::vector<Index>*> leaves;
      for (const Index t : part) leaves.push_back(&sorted_[static_cast<std::size_t>(t)]);
      local = optimal_subtree(leaves, external, log2_dimensions_, Objective::flops);
    } else {
      Network sub;
      sub.dimensions = network_.dimensions;  // global index ids; unused ones get a dummy carrier below
      for (const Index t : part) sub.tensors.push_back(sorted_[static_cast<std::size_t>(t)]);
      sub.output = external;
      local = greedy_path(compact(sub));
    }
    std::vector<Index> ids(part.begin(), part.end());
    for (const PathStep& step : local.steps) ids.push_back(emit(ids[static_cast<std::size_t>(step[0])], ids[static_cast<std::size_t>(step[1])]));
    return ids.back();
  }

  // Renumbers the indices of a sub-network to those it uses.
  static Network compact(const Network& sub) {
    std::vector<Index> map(sub.dimensions.size(), -1);
    Network out;
    for (const std::vector<Index>& tensor : sub.tensors) {
      std::vector<Index> renamed;
      for (const Index i : tensor) {
        if (map[static_cast<std::size_t>(i)] < 0) {
          map[static_cast<std::size_t>(i)] = out.index_count();
          out.dimensions.push_back(sub.dimensions[static_cast<std::size_t>(i)]);
        }
        renamed.push_back(map[static_cast<std::size_t>(i)]);
      }
      out.tensors.push_back(std::move(renamed));
    }
    for (const Index i : sub.output) out.output.push_back(map[static_cast<std::size_t>(i)]);
    return out;
  }

  BisectionGraph part_graph(const std::vector<Index>& part) {
    for (std::size_t v = 0; v < part.size(); ++v) local_[static_cast<std::size_t>(part[v])] = static_cast<Index>(v);
    std::vector<WeightedEdge> edges;
    std::vector<Index> inside;
    std::vector<char> seen(0);
    std::vector<Index> touched;
    for (const Index t : part)
      for (const Index i : sorted_[static_cast<std::size_t>(t)]) {
        if (count_in_part_[static_cast<std::size_t>(i)]++ == 0) touched.push_back(i);
      }
    for (const Index i : touched) {
      count_in_part_[static_cast<std::size_t>(i)] = 0;
      inside.clear();
      for (const Index t : carriers_[static_cast<std::size_t>(i)])
        if (local_[static_cast<std::size_t>(t)] >= 0) inside.push_back(local_[static_cast<std::size_t>(t)]);
      if (inside.size() < 2) continue;
      const double w = log2_dimensions_[static_cast<std::size_t>(i)] / static_cast<double>(inside.size() - 1);
      for (std::size_t x = 0; x < inside.size(); ++x)
        for (std::size_t y = x + 1; y < inside.size(); ++y) edges.push_back({inside[x], inside[y], w});
    }
    BisectionGraph graph = make_bisection_graph(static_cast<Index>(part.size()), std::move(edges));
    if (parameters_.outside_weight > 0) {
      // A tensor's legs that leave the part: open ones and those to tensors outside it.
      graph.pull.assign(part.size(), 0.0);
      for (std::size_t v = 0; v < part.size(); ++v)
        for (const Index i : sorted_[static_cast<std::size_t>(part[v])]) {
          bool leaves = is_output_[static_cast<std::size_t>(i)] != 0;
          for (const Index t : carriers_[static_cast<std::size_t>(i)]) leaves = leaves || local_[static_cast<std::size_t>(t)] < 0;
          if (leaves) graph.pull[v] += parameters_.outside_weight * log2_dimensions_[static_cast<std::size_t>(i)];
        }
    }
    for (const Index t : part) local_[static_cast<std::size_t>(t)] = -1;
    return graph;
  }

  const Network& network_;
  const PartitionTrialParameters& parameters_;
  Rng& rng_;
  std::vector<double> log2_dimensions_;
  std::vector<Index> multiplicity_;
  std::vector<char> is_output_;
  std::vector<std::vector<Index>> carriers_;
  std::vector<std::vector<Index>> sorted_;
  std::vector<Index> local_;
  std::vector<Index> count_in_part_;
  Index next_id_;
  SsaPath path_;
};

}  // namespace detail

// Refines a complete path: local annealing, subtree reconfiguration, then annealing (and one
// more reconfiguration pass after it), as `parameters` ask; `stop()` ends it early. With the
// width objective the local annealing never widens the tree.
template <class Stop>
SsaPath refine_path(const Network& network, SsaPath path, const PartitionTrialParameters& parameters, Rng& rng,
                    Objective objective, Stop&& stop) {
  if (network.tensor_count() < 3 || (parameters.subtree_size == 0 && parameters.anneal_sweeps == 0 && parameters.local_anneal.sweeps == 0))
    return path;
  ContractionTree tree(network, path);
  if (parameters.local_anneal.sweeps > 0) {
    LocalAnnealParameters local = parameters.local_anneal;
    if (objective == Objective::width) local.max_log2_size = std::min(local.max_log2_size, tree.log2_width());
    tree.local_anneal(rng, local, stop);
  }
  if (parameters.subtree_size > 0) tree.reconfigure({parameters.subtree_size, parameters.reconfigure_passes}, objective, stop);
  if (parameters.anneal_sweeps > 0 && !stop()) {
    tree.anneal(rng, {parameters.anneal_t_start, parameters.anneal_t_end, parameters.anneal_sweeps}, objective, stop);
    if (parameters.subtree_size > 0) tree.reconfigure({parameters.subtree_size, 1}, objective, stop);
  }
  return tree.ssa_path();
}

// One partition trial: the first tree (bisection or randomized greedy), then the refinements.
// `stop()` ends the refinements early (the tree found so far is returned).
template <class Stop>
SsaPath partition_trial(const Network& network, const PartitionTrialParameters& parameters, Rng& rng, Objective objective,
                        Stop&& stop) {
  parameters.validate();
  if (network.tensor_count() == 1) return SsaPath{};
  SsaPath path = parameters.builder == TreeBuilder::bisection ? detail::PartitionBuilder(network, parameters, rng).build()
                                                              : greedy_path(network, parameters.greedy, rng);
  return refine_path(network, std::move(path), parameters, rng, objective, stop);
}

inline SsaPath partition_trial(const Network& network, const PartitionTrialParameters& parameters, Rng& rng,
                               Objective objective = Objective::flops) {
  return partition_trial(network, parameters, rng, objective, [] { return false; });
}

// ---------------------------------------------------------------- the hyper-optimized search
// The knobs a trial draws, each from a range (log-uniform where marked).
struct PartitionSearchParameters {
  PartitionTrialParameters base{};  // everything not drawn (its local_anneal is replaced by the draw)
  double bisection_fraction = 0.5;  // probability that a fresh draw builds by bisection (else greedy), in [0, 1]
  double imbalance_min = 0.01, imbalance_max = 0.6;          // log-uniform
  Index leaf_size_min = 4, leaf_size_max = 12;               // uniform integer; DP up to 12
  double balance_weight_min = 0.3, balance_weight_max = 10;  // log-uniform
  double kspin_fraction = 0.5;  // probability that a bisection uses K-spin replicas (else random starts)
  // The probability that a fresh trial anneals its first tree locally (TreeSA's annealing, with
  // the schedule `local_anneal`) before refining it, in [0, 1]. Annealed trials cost about
  // 0.4 s each on Sycamore m20 (7x a plain greedy trial) and gave every best m20 tree measured.
  double local_anneal_fraction = 0.5;
  LocalAnnealParameters local_anneal{};  // sweeps >= 1
  double costmod_min = 0.1, costmod_max = 4.0;               // greedy builder, log-uniform
  double temperature_min = 0.001, temperature_max = 1.0;     // greedy builder, log-uniform
  Index subtree_size_min = 8, subtree_size_max = 10;         // reconfiguration window, uniform integer
  // Every generation after the first starts with one polish trial: the best tree so far,
  // reconfigured with this window (0 = no polish trials; else 3..12, larger than the drawn ones).
  Index polish_subtree_size = 12;
  // The share of a later generation's other trials that improve the best tree so far by a
  // large-neighbourhood search (ContractionTree::neighbourhood_search: `neighbourhood_steps`
  // re-contractions of `neighbourhood_size` nodes along randomized greedy paths with costmod
  // `neighbourhood_costmod` and the trial's drawn temperature, refined with the trial's window,
  // each kept only when it lowers the cost unless annealed, below).
  double perturb_fraction = 0.75;
  // The share of those trials that instead re-anneal the best tree locally, warm: the schedule
  // `local_anneal` from beta reanneal_beta_start (> 0, <= local_anneal.beta_end) with
  // `reanneal_levels` levels (>= 1), then refined with the trial's window. In [0, 1]; 0.5 did best
  // on Sycamore m20 at 64 trials (log10 F 18.027 against 18.054 on one seed of three, equal on two).
  double reanneal_fraction = 0.5;
  double reanneal_beta_start = 1.0;
  Index reanneal_levels = 200;
  // When the neighbourhood trials start: after this share of the trial limit (with one) or of
  // the time limit, in [0, 1]; fresh trials alone before it, to find a good basin first.
  double exploit_after = 0.5;
  Index neighbourhood_steps = 400;
  Index neighbourhood_size = 24;
  double neighbourhood_costmod = 1.0;
  // NeighbourhoodParameters::focus of those trials: the share of their steps whose region is
  // rooted above a node drawn in proportion to its step's cost (else uniformly), in [0, 1].
  double neighbourhood_focus = 0.0;
  // Their Metropolis start temperature (log2 F units), drawn log-uniformly per trial from
  // [min, max]; 0 and 0 = keep only improvements (else 0 < min <= max). It falls geometrically to
  // neighbourhood_cooling times itself at the last step, in (0, 1].
  double neighbourhood_t_start_min = 0.0, neighbourhood_t_start_max = 0.0;
  double neighbourhood_cooling = 0.1;
  Index generation = 8;         // trials per generation (>= 1)
  double explore = 0.25;        // probability that a draw ignores the best trials so far
  Index elite = 4;              // other draws perturb one of the best `elite` trials

  void validate() const {
    constexpr const char* where = "PartitionSearchParameters";
    detail::validate_nested(base, where, "base");
    auto unit = [&](double value, const char* name) {
      detail::require(value >= 0 && value <= 1, where, name, " must lie in [0, 1]");
    };
    auto range = [&](double low, double high, const char* name) {
      detail::require(std::isfinite(low) && std::isfinite(high) && low > 0 && low <= high, where, name,
                      " must be a range 0 < min <= max");
    };
    unit(bisection_fraction, "bisection_fraction");
    range(imbalance_min, imbalance_max, "imbalance");
    detail::require(imbalance_max <= 1, where, "imbalance_max must be <= 1");
    detail::require(leaf_size_min >= 2 && leaf_size_min <= leaf_size_max && leaf_size_max <= 14, where,
                    "leaf_size must be a range 2 <= min <= max <= 14");
    range(balance_weight_min, balance_weight_max, "balance_weight");
    unit(kspin_fraction, "kspin_fraction");
    unit(local_anneal_fraction, "local_anneal_fraction");
    detail::validate_nested(local_anneal, where, "local_anneal");
    detail::require(local_anneal.sweeps >= 1, where, "local_anneal.sweeps must be >= 1 (local_anneal_fraction = 0 turns it off)");
    range(costmod_min, costmod_max, "costmod");
    range(temperature_min, temperature_max, "temperature");
    detail::require(subtree_size_min >= 3 && subtree_size_min <= subtree_size_max && subtree_size_max <= 12, where,
                    "subtree_size must be a range 3 <= min <= max <= 12");
    detail::require(polish_subtree_size == 0 || (polish_subtree_size >= 3 && polish_subtree_size <= 12), where,
                    "polish_subtree_size must be 0 or lie in [3, 12]");
    detail::require(generation >= 1, where, "generation must be >= 1");
    unit(explore, "explore");
    unit(perturb_fraction, "perturb_fraction");
    unit(reanneal_fraction, "reanneal_fraction");
    detail::require(std::isfinite(reanneal_beta_start) && reanneal_beta_start > 0 && reanneal_beta_start <= local_anneal.beta_end, where,
                    "reanneal_beta_start must lie in (0, local_anneal.beta_end]");
    detail::require(reanneal_levels >= 1, where, "reanneal_levels must be >= 1");
    unit(exploit_after, "exploit_after");
    detail::require(neighbourhood_steps >= 1, where, "neighbourhood_steps must be >= 1");
    detail::require(neighbourhood_size >= 3, where, "neighbourhood_size must be >= 3");
    detail::require(std::isfinite(neighbourhood_costmod) && neighbourhood_costmod > 0, where,
                    "neighbourhood_costmod must be finite and > 0");
    unit(neighbourhood_focus, "neighbourhood_focus");
    if (neighbourhood_t_start_min != 0 || neighbourhood_t_start_max != 0)
      range(neighbourhood_t_start_min, neighbourhood_t_start_max, "neighbourhood_t_start");
    detail::require(std::isfinite(neighbourhood_cooling) && neighbourhood_cooling > 0 && neighbourhood_cooling <= 1, where,
                    "neighbourhood_cooling must lie in (0, 1]");
    detail::require(elite >= 1, where, "elite must be >= 1");
  }
};

// A trial's knobs: each a coordinate in [0, 1) that knob_parameters maps onto its range in
// PartitionSearchParameters (log-uniform or uniform integer as marked there); the categorical
// ones choose by a threshold.
struct PartitionKnobs {
  double builder = 0;         // below bisection_fraction: TreeBuilder::bisection, else greedy
  double imbalance = 0;       // BisectionParameters::imbalance in [imbalance_min, imbalance_max]
  double leaf_size = 0;       // leaf_size in [leaf_size_min, leaf_size_max]
  double balance_weight = 0;  // BisectionParameters::balance_weight in [balance_weight_min, balance_weight_max]
  double kspin_starts = 0;    // below kspin_fraction: K-spin replicas, else random balanced starts
  double costmod = 0;         // the greedy builder's costmod in [costmod_min, costmod_max]
  double temperature = 0;     // the greedy temperature in [temperature_min, temperature_max] (also the neighbourhood search's)
  double subtree_size = 0;    // the reconfiguration window in [subtree_size_min, subtree_size_max]
  double neighbourhood_t_start = 0;  // the neighbourhood search's Metropolis start temperature
  double local_anneal = 0;    // below local_anneal_fraction: anneal the first tree locally

  // visit(knob) on every knob in the order above, the order in which they are drawn.
  template <class Visit>
  void for_each(Visit&& visit) {
    for (double* knob : {&builder, &imbalance, &leaf_size, &balance_weight, &kspin_starts, &costmod, &temperature,
                         &subtree_size, &neighbourhood_t_start, &local_anneal})
      visit(*knob);
  }
  bool operator==(const PartitionKnobs&) const = default;
};

// Knobs drawn uniformly from the unit cube.
inline PartitionKnobs uniform_knobs(Rng& rng) {
  PartitionKnobs knobs;
  knobs.for_each([&](double& knob) { knob = uniform01(rng); });
  return knobs;
}

// Knobs near `parent`: every knob moved by a normal step of 0.1 (clamped to [0, 1)), then each
// categorical knob (builder, start kind, local annealing) redrawn with probability 0.1, else
// kept as the parent's.
inline PartitionKnobs perturbed_knobs(const PartitionKnobs& parent, Rng& rng) {
  PartitionKnobs knobs = parent;
  knobs.for_each([&](double& knob) { knob = std::clamp(knob + 0.1 * standard_normal(rng), 0.0, 1.0 - 1e-12); });
  knobs.builder = uniform01(rng) < 0.1 ? uniform01(rng) : parent.builder;
  knobs.kspin_starts = uniform01(rng) < 0.1 ? uniform01(rng) : parent.kspin_starts;
  knobs.local_anneal = uniform01(rng) < 0.1 ? uniform01(rng) : parent.local_anneal;
  return knobs;
}

// The neighbourhood search of a trial with `knobs` (its drawn greedy temperature and window).
inline NeighbourhoodParameters knob_neighbourhood(const PartitionSearchParameters& search, const PartitionKnobs& knobs,
                                                  const PartitionTrialParameters& trial) {
  NeighbourhoodParameters n;
  n.steps = search.neighbourhood_steps;
  n.frontier_size = search.neighbourhood_size;
  n.greedy = GreedyParameters{search.neighbourhood_costmod, trial.greedy.temperature};
  n.window = std::max<Index>(3, trial.subtree_size);
  n.focus = search.neighbourhood_focus;
  if (search.neighbourhood_t_start_max > 0) {
    n.t_start = search.neighbourhood_t_start_min *
                std::pow(search.neighbourhood_t_start_max / search.neighbourhood_t_start_min, knobs.neighbourhood_t_start);
    n.t_end = n.t_start * search.neighbourhood_cooling;
  }
  return n;
}

// The trial parameters of `knobs`: search.base with the drawn fields set.
inline PartitionTrialParameters knob_parameters(const PartitionSearchParameters& search, const PartitionKnobs& knobs) {
  auto log_range = [](double low, double high, double t) { return low * std::pow(high / low, t); };
  auto int_range = [](Index low, Index high, double t) {
    return std::min(high, low + static_cast<Index>(t * static_cast<double>(high - low + 1)));
  };
  PartitionTrialParameters p = search.base;
  p.builder = knobs.builder < search.bisection_fraction ? TreeBuilder::bisection : TreeBuilder::greedy;
  p.bisection.imbalance = log_range(search.imbalance_min, search.imbalance_max, knobs.imbalance);
  p.leaf_size = int_range(search.leaf_size_min, search.leaf_size_max, knobs.leaf_size);
  p.optimal_leaf_size = std::min<Index>(p.leaf_size, 12);
  p.bisection.balance_weight = log_range(search.balance_weight_min, search.balance_weight_max, knobs.balance_weight);
  if (knobs.kspin_starts >= search.kspin_fraction) p.bisection.kspin_replicas = 0;
  else if (p.bisection.kspin_replicas == 0) p.bisection.kspin_replicas = 4;
  p.greedy.costmod = log_range(search.costmod_min, search.costmod_max, knobs.costmod);
  p.greedy.temperature = log_range(search.temperature_min, search.temperature_max, knobs.temperature);
  p.subtree_size = int_range(search.subtree_size_min, search.subtree_size_max, knobs.subtree_size);
  p.local_anneal = search.local_anneal;
  if (knobs.local_anneal >= search.local_anneal_fraction) p.local_anneal.sweeps = 0;
  return p;
}

// The result of partition_search: the path search's result, and the knobs of its best trial.
struct PartitionSearchResult {
  SearchResult search;
  PartitionKnobs best_knobs{};
  PartitionTrialParameters best_parameters{};
};

// The anytime hyper-optimized partition search under `objective`. Callbacks as in search.hpp;
// on_end gets result.search.
template <class... Callbacks>
PartitionSearchResult partition_search(const Network& network, const PartitionSearchParameters& parameters,
                                       const Budget& budget, Objective objective, Callbacks&&... callbacks) {
  static_assert(detail::check_path_callbacks<Callbacks...>());
  validate(network);
  parameters.validate();
  detail::validate_search_budget(budget, "Budget");
  detail::begin_all(network, callbacks...);
  const Stopwatch clock;
  struct Done {
    double score;
    std::int64_t trial;
    PartitionKnobs knobs;
  };
  std::vector<Done> done;
  PartitionSearchResult result;
  bool have = false;
  std::int64_t trials = 0;
  Status status = Status::time_limit;
  // Forwards improvements of the whole search (not of one generation) to the callbacks.
  struct Forward {
    const ContractionCost* best = nullptr;
    Objective objective;
    std::int64_t offset = 0;
    double time_offset = 0;
    bool stopped = false;
    std::tuple<Callbacks&...> targets;
    bool on_step(const PathProgress& info) {
      if (best != nullptr && !better(info.cost, *best, objective)) return false;
      const PathProgress shifted{info.cost, info.elapsed_s + time_offset, info.trial + offset};
      bool asked = false;
      std::apply([&](auto&... c) { ((asked = hooks::step(c, shifted) || asked), ...); }, targets);
      stopped = stopped || asked;
      return asked;
    }
  };
  for (std::int64_t g = 0;; ++g) {
    const double elapsed = clock.elapsed_s();
    if (elapsed >= budget.time_limit_s && g > 0) break;
    std::int64_t count = parameters.generation;
    if (budget.trial_limit > 0) count = std::min<std::int64_t>(count, budget.trial_limit - trials);
    if (count <= 0) {
      status = Status::iteration_limit;
      break;
    }
    // The knobs of this generation, drawn from the finished ones only.
    Rng draw(mix_seed(budget.seed, 0x7e57ab1e00000000ULL + static_cast<std::uint64_t>(g)));
    std::sort(done.begin(), done.end(), [](const Done& a, const Done& b) { return a.score != b.score ? a.score < b.score : a.trial < b.trial; });
    std::vector<PartitionKnobs> knobs(static_cast<std::size_t>(count));
    for (PartitionKnobs& k : knobs) {
      if (done.empty() || uniform01(draw) < parameters.explore) {
        k = uniform_knobs(draw);
      } else {
        const std::size_t pick = uniform_index(draw, std::min<std::size_t>(done.size(), static_cast<std::size_t>(parameters.elite)));
        k = perturbed_knobs(done[pick].knobs, draw);
      }
    }
    // Trial 0 of a later generation polishes the best tree so far with a wider window.
    const bool polish = have && parameters.polish_subtree_size > 0;
    PartitionTrialParameters polish_parameters = parameters.base;
    polish_parameters.subtree_size = parameters.polish_subtree_size;
    polish_parameters.reconfigure_passes = 2;
    polish_parameters.anneal_sweeps = 0;
    if (polish) knobs[0] = result.best_knobs;
    // Trials 1..perturbed of a later generation perturb the best tree (with their drawn window).
    const bool exploiting = budget.trial_limit > 0
                                ? static_cast<double>(trials) >= parameters.exploit_after * static_cast<double>(budget.trial_limit)
                                : elapsed >= parameters.exploit_after * budget.time_limit_s;
    const std::int64_t perturbed =
        have && exploiting && network.tensor_count() >= 3
            ? static_cast<std::int64_t>(std::floor(parameters.perturb_fraction * static_cast<double>(count - 1)))
            : 0;
    Budget part = budget;
    part.trial_limit = count;
    part.time_limit_s = std::max(1e-3, budget.time_limit_s - elapsed);
    part.seed = mix_seed(budget.seed, static_cast<std::uint64_t>(g) + 1);
    std::vector<double> scores(static_cast<std::size_t>(count), std::numeric_limits<double>::infinity());
    Forward forward{have ? &result.search.cost : nullptr, objective, trials, elapsed, false, std::tie(callbacks...)};
    SearchResult generation_result = detail::run_trials(
        network, part, objective,
        [&](std::int64_t t, Rng& rng, auto&& deadline) {
          const PartitionTrialParameters p = knob_parameters(parameters, knobs[static_cast<std::size_t>(t)]);
          SsaPath path;
          if (t == 0 && polish) {
            path = refine_path(network, result.search.path, polish_parameters, rng, objective, deadline);
          } else if (t >= 1 && t <= perturbed && uniform01(rng) < parameters.reanneal_fraction) {
            PartitionTrialParameters warm = p;
            warm.local_anneal = parameters.local_anneal;
            warm.local_anneal.beta_start = parameters.reanneal_beta_start;
            warm.local_anneal.levels = parameters.reanneal_levels;
            path = refine_path(network, result.search.path, warm, rng, objective, deadline);
          } else if (t >= 1 && t <= perturbed) {
            ContractionTree tree(network, result.search.path);
            tree.neighbourhood_search(rng, knob_neighbourhood(parameters, knobs[static_cast<std::size_t>(t)], p), objective,
                                      deadline);
            path = tree.ssa_path();
          } else {
            path = partition_trial(network, p, rng, objective, deadline);
          }
          const ContractionCost cost = contraction_cost(network, path);
          scores[static_cast<std::size_t>(t)] = objective == Objective::flops ? cost.flops.log2() : cost.log2_width * 1e6 + cost.flops.log2();
          return path;
        },
        forward);
    for (std::int64_t t = 0; t < count; ++t)  // the trials that finished (all of them, unless time ran out)
      if (std::isfinite(scores[static_cast<std::size_t>(t)])) done.push_back({scores[static_cast<std::size_t>(t)], trials + t, knobs[static_cast<std::size_t>(t)]});
    if (generation_result.best_trial >= 0 && (!have || better(generation_result.cost, result.search.cost, objective))) {
      have = true;
      result.search.path = std::move(generation_result.path);
      result.search.cost = generation_result.cost;
      result.search.best_trial = trials + generation_result.best_trial;
      result.search.time_to_best_s = elapsed + generation_result.time_to_best_s;
      result.best_knobs = knobs[static_cast<std::size_t>(generation_result.best_trial)];
      result.best_parameters = knob_parameters(parameters, result.best_knobs);
    }
    trials += generation_result.trials;
    if (forward.stopped) {
      status = Status::stopped_by_callback;
      break;
    }
    if (generation_result.status == Status::interrupted) {  // Ctrl-C: no further generation
      status = Status::interrupted;
      break;
    }
  }
  result.search.trials = trials;
  result.search.time_s = clock.elapsed_s();
  result.search.status = status;
  result.search.method = Method::partition;
  detail::end_all(result.search, callbacks...);
  return result;
}

}  // namespace kspin::tnco
