// kspin/tnco/slice_finder.hpp - choosing the indices to slice (slicing.hpp) so that a plan fits a
// memory target, as cotengra does:
//   slice_path: cotengra's SliceFinder on a fixed path. Greedily slice, one index at a time, the
//       index of an intermediate above the target whose slicing gives the smallest total F
//       (slicing i multiplies every step without i by d_i, so the best index is in the costly
//       steps), with Gumbel noise on log2 total F over `repeats` runs (the first without noise),
//       until the width is at most the target and there are at least min_slices slices; the
//       cheapest run wins. A run then unslices the indices it no longer needs.
//   slice_and_reconfigure: cotengra's slice_and_reconfigure. The same selection in rounds, each
//       halving the largest intermediate (or reaching the target), the tree's subtrees
//       re-contracted optimally for the sliced network (ContractionTree::reconfigure) between
//       rounds; the reconfigured tree may widen, so rounds go on until the target holds.
//   anneal_while_slicing: slicing inside the local annealing (TreeSA's way): one index at a
//       time between annealing levels that penalize the width above the target, slices swapped
//       once it is met, so the tree adapts to its slices; finished by slice_and_reconfigure.
//   anneal_sliced_plan: local annealing of a sliced plan's tree within the target, kept where
//       it lowers the total F.
// A target (SliceTarget) is in log2 elements per intermediate of one slice, or in bytes of a
// dtype (log2_width_for_memory). Where no plan can meet it (an input tensor above it, the output
// above it without output slicing, more min_slices than all sliceable indices give),
// check_slice_target throws std::invalid_argument with the reason, before any work.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/slicing.hpp"
#include "kspin/tnco/tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::tnco {

// The element types an executor contracts, for a memory target in bytes.
enum class Dtype { float32, float64, complex64, complex128 };

inline std::string_view to_string(Dtype dtype) {
  switch (dtype) {
    case Dtype::float32: return "float32";
    case Dtype::float64: return "float64";
    case Dtype::complex64: return "complex64";
    case Dtype::complex128: break;
  }
  return "complex128";
}
inline int bytes_per_element(Dtype dtype) {
  switch (dtype) {
    case Dtype::float32: return 4;
    case Dtype::float64: return 8;
    case Dtype::complex64: return 8;
    case Dtype::complex128: break;
  }
  return 16;
}
// The dtype named `text` (as to_string writes it); std::invalid_argument otherwise.
inline Dtype parse_dtype(std::string_view text) {
  for (const Dtype dtype : {Dtype::float32, Dtype::float64, Dtype::complex64, Dtype::complex128})
    if (text == to_string(dtype)) return dtype;
  throw std::invalid_argument("dtype must be float32, float64, complex64 or complex128, got '" + std::string(text) + "'");
}

// log2 of the number of `dtype` elements that fit in `bytes` (floor(bytes / element size)), the
// width target of a memory limit; std::invalid_argument unless bytes is finite and holds one.
inline double log2_width_for_memory(double bytes, Dtype dtype) {
  const double size = bytes_per_element(dtype);
  detail::require(std::isfinite(bytes) && bytes >= size, "log2_width_for_memory", "bytes must be finite and hold one ",
                  to_string(dtype), " element (", bytes_per_element(dtype), " bytes), got ", bytes);
  return std::log2(std::floor(bytes / size));
}

// What a sliced plan must meet.
struct SliceTarget {
  // log2 of the largest intermediate of one slice, in elements (>= 0; infinity = no limit).
  double max_log2_width = std::numeric_limits<double>::infinity();
  std::int64_t min_slices = 1;  // at least this many slices, for parallelism (>= 1)
  bool slice_outputs = false;   // whether output indices may be sliced (each slice a block of the output)

  bool active() const { return max_log2_width < std::numeric_limits<double>::infinity() || min_slices > 1; }
  void validate() const {
    constexpr const char* where = "SliceTarget";
    detail::require(!std::isnan(max_log2_width) && max_log2_width >= 0, where, "max_log2_width must be >= 0 (or infinite)");
    detail::require(min_slices >= 1, where, "min_slices must be >= 1");
  }
};

// How the slices are searched.
struct SliceFinderParameters {
  Index repeats = 8;         // greedy runs per selection, the first without noise (>= 1)
  double temperature = 0.1;  // Gumbel noise on each candidate's log2 total F (finite, >= 0)
  // slice_and_reconfigure: the subtree window between rounds (0 = none; else in [3, 12]) and the
  // passes of each reconfiguration (>= 1).
  Index subtree_size = 8;
  int reconfigure_passes = 2;
  // anneal_sliced_plan (find_plan runs it on its plan): rounds of local annealing of the sliced
  // tree within the target (0 = none), each with this schedule. On six m20 trees sliced to width
  // 30, 8 rounds took about 1.5 s and lowered log10 F by 0.1 to 0.8 (4 rounds: 0.7 s, a little less).
  Index anneal_rounds = 8;
  LocalAnnealParameters anneal{.levels = 100, .sweeps = 10, .beta_start = 1.0};
  // anneal_while_slicing (find_plan slices its trees this way; sweeps = 0: not at all): at each
  // of its levels the tree is annealed on the sliced network with the width above the target as
  // a penalty (width_weight per log2 unit), then one more index is sliced while the width is
  // above the target, or the slices the tree no longer needs are unsliced. The defaults were chosen on Sycamore m20 at width 30 (development runs, bench/README.md):
  // 4000 levels of 50 sweeps (about 14 s per tree there; 1000 levels gave a wider spread of
  // totals over the trees), beta 1 to 15, a penalty of 0.2 per log2 unit, a slice added at most
  // every 4 levels, and the swap on.
  LocalAnnealParameters slicing_anneal{.levels = 4000, .sweeps = 50, .beta_start = 1.0, .width_weight = 0.2};
  Index slice_every = 4;     // levels between two added slices (>= 1)
  // Once the width is met, unslice the slice whose removal widens the least, for the next
  // levels to anneal around (and slice again where they must): a walk over the slice sets.
  bool swap_slices = true;
  // find_plan's continuation of its best plan: anneal_while_slicing from that plan with this
  // schedule, in rounds until the time limit (once under a trial limit or where the method has
  // no sliced trials), each kept where it lowers the total F; continuation_share of the time
  // left after the search goes to it, the rest to the sliced trials (0 = no continuation, in
  // [0, 1)). Chosen on m20 (development runs, bench/README.md): a share of 0.3 from beta 1
  // (from beta 4 it found nothing).
  LocalAnnealParameters continuation_anneal{.levels = 4000, .sweeps = 50, .beta_start = 1.0, .width_weight = 0.2};
  double continuation_share = 0.3;
  // find_plan with the partition search: the share of the budget (of its trial limit, else of
  // its time limit) spent on sliced trials, partition trees each sliced by anneal_while_slicing
  // and scored by their total F, in [0, 1); the search has the rest. 0.8: on m20 the starting
  // tree's unsliced F does not predict its sliced total (bench/README.md), so the unsliced
  // search's best path is no better a start than a trial's.
  double sliced_trial_share = 0.8;

  void validate() const {
    constexpr const char* where = "SliceFinderParameters";
    detail::require(anneal_rounds >= 0, where, "anneal_rounds must be >= 0");
    detail::require(sliced_trial_share >= 0 && sliced_trial_share < 1, where, "sliced_trial_share must lie in [0, 1)");
    detail::validate_nested(anneal, where, "anneal");
    detail::validate_nested(slicing_anneal, where, "slicing_anneal");
    detail::require(slice_every >= 1, where, "slice_every must be >= 1");
    detail::validate_nested(continuation_anneal, where, "continuation_anneal");
    detail::require(continuation_share >= 0 && continuation_share < 1, where, "continuation_share must lie in [0, 1)");
    detail::require(repeats >= 1, where, "repeats must be >= 1");
    detail::require(std::isfinite(temperature) && temperature >= 0, where, "temperature must be finite and >= 0");
    detail::require(subtree_size == 0 || (subtree_size >= 3 && subtree_size <= 12), where,
                    "subtree_size must be 0 or lie in [3, 12]");
    detail::require(reconfigure_passes >= 1, where, "reconfigure_passes must be >= 1");
  }
};

// Tolerance of the width comparisons (sums of log2 dimensions that are not powers of two).
constexpr double width_tolerance = 1e-9;

// Whether `cost` meets `target` (the width and the number of slices; output slicing is
// validate_plan's to check).
inline bool meets_target(const SlicedCost& cost, const SliceTarget& target) {
  const bool enough = !cost.slice_count || *cost.slice_count >= static_cast<std::uint64_t>(target.min_slices);
  return cost.log2_width() <= target.max_log2_width + width_tolerance && enough;
}

namespace detail {
inline std::vector<char> sliceable_indices(const Network& network, bool slice_outputs) {
  std::vector<char> sliceable(static_cast<std::size_t>(network.index_count()), 0);
  for (Index i = 0; i < network.index_count(); ++i) sliceable[static_cast<std::size_t>(i)] = network.dimensions[static_cast<std::size_t>(i)] > 1;
  if (!slice_outputs)
    for (const Index i : network.output) sliceable[static_cast<std::size_t>(i)] = 0;
  return sliceable;
}

inline std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b) {
  return b != 0 && a > std::numeric_limits<std::uint64_t>::max() / b ? std::numeric_limits<std::uint64_t>::max() : a * b;
}
}  // namespace detail

// Throws std::invalid_argument, naming the reason, when no plan can meet `target` on `network`:
// an input tensor above the width (slicing shrinks the intermediates, not the inputs an
// executor holds), the output above it when output indices may not be sliced (the last
// intermediate is the output), or min_slices above the product of every sliceable dimension.
inline void check_slice_target(const Network& network, const SliceTarget& target, std::string_view where = "slicing") {
  validate(network, where);
  detail::validate_nested(target, where, "target");
  const std::vector<double> w = log2_dimensions(network);
  const auto log2_size = [&](const std::vector<Index>& indices) {
    double total = 0;
    for (const Index i : indices) total += w[static_cast<std::size_t>(i)];
    return total;
  };
  for (Index t = 0; t < network.tensor_count(); ++t) {
    const double size = log2_size(network.tensors[static_cast<std::size_t>(t)]);
    detail::require(size <= target.max_log2_width + width_tolerance, where, "input tensor ", t, " has log2 size ", size,
                    ", above the target width ", target.max_log2_width,
                    " (slicing shrinks the intermediates, not the inputs)");
  }
  const double output = log2_size(network.output);
  detail::require(target.slice_outputs || output <= target.max_log2_width + width_tolerance, where, "the output has log2 size ",
                  output, ", above the target width ", target.max_log2_width,
                  "; only slicing output indices could meet it, and that is not allowed");
  const std::vector<char> sliceable = detail::sliceable_indices(network, target.slice_outputs);
  std::uint64_t most = 1;
  for (Index i = 0; i < network.index_count(); ++i)
    if (sliceable[static_cast<std::size_t>(i)])
      most = detail::saturating_product(most, static_cast<std::uint64_t>(network.dimensions[static_cast<std::size_t>(i)]));
  detail::require(most >= static_cast<std::uint64_t>(target.min_slices), where, "min_slices ", target.min_slices,
                  " is more than the ", most, " slices of every sliceable index together");
}

namespace detail {

// The steps of a path with a set of sliced indices: each step's log2 cost (the product of the
// dimensions of both tensors' indices) and its result's log2 size with the sliced indices
// removed, and for every index the steps whose tensors or result carry it, so that slicing one
// more index is costed in the steps it touches.
class SliceModel {
 public:
  SliceModel(const Network& network, const SsaPath& path, const std::vector<Index>& sliced)
      : w_(log2_dimensions(network)), dimensions_(network.dimensions), in_step_(w_.size()), in_result_(w_.size()),
        is_sliced_(w_.size(), 0) {
    ContractionState state(network);
    for (const PathStep& step : path.steps) {
      const auto s = static_cast<Index>(step_.size());
      double cost = 0;
      state.visit_union(step[0], step[1], [&](Index i, Index) {
        cost += w_[static_cast<std::size_t>(i)];
        in_step_[static_cast<std::size_t>(i)].push_back(s);
      });
      const Index result = state.contract(step[0], step[1]);
      for (const Index i : state.indices(result)) in_result_[static_cast<std::size_t>(i)].push_back(s);
      step_.push_back(cost);
      size_.push_back(state.log2_size(result));
    }
    for (const Index i : sliced) slice(i);
  }

  bool sliced(Index i) const { return is_sliced_[static_cast<std::size_t>(i)] != 0; }
  const std::vector<Index>& sliced_indices() const { return sliced_; }
  std::uint64_t slice_count() const { return count_; }
  double log2_width() const {
    double width = -std::numeric_limits<double>::infinity();
    for (const double s : size_) width = std::max(width, s);
    return width;
  }
  double log2_flops_per_slice() const {
    double total = -std::numeric_limits<double>::infinity();
    for (const double s : step_) total = log2_add(total, s);
    return total;
  }
  double log2_total() const { return log2_flops_per_slice() + log2_slices_; }
  bool meets(const SliceTarget& target) const {
    return log2_width() <= target.max_log2_width + width_tolerance && count_ >= static_cast<std::uint64_t>(target.min_slices);
  }

  // The indices of the results above `log2_width` (each once, in increasing order).
  std::vector<Index> indices_above(double log2_width) const {
    std::vector<char> seen(w_.size(), 0);
    for (std::size_t i = 0; i < w_.size(); ++i)
      for (const Index s : in_result_[i])
        if (size_[static_cast<std::size_t>(s)] > log2_width + width_tolerance && !is_sliced_[i]) seen[i] = 1;
    std::vector<Index> found;
    for (std::size_t i = 0; i < w_.size(); ++i)
      if (seen[i]) found.push_back(static_cast<Index>(i));
    return found;
  }

  // log2 of the total F with `i` sliced as well: the steps that carry i lose a factor d_i, the
  // slices gain it. `top` and `sum` are the current largest step and sum_s 2^(step_s - top).
  double log2_total_with(Index i, double top, double sum) const {
    const double wi = w_[static_cast<std::size_t>(i)];
    double carried = 0;
    for (const Index s : in_step_[static_cast<std::size_t>(i)]) carried += std::exp2(step_[static_cast<std::size_t>(s)] - top);
    const double rest = std::max(sum - carried * (1 - std::exp2(-wi)), sum * 1e-300);
    return std::log2(rest) + top + log2_slices_ + wi;
  }
  // The current top and sum for log2_total_with.
  std::pair<double, double> step_scale() const {
    double top = -std::numeric_limits<double>::infinity();
    for (const double s : step_) top = std::max(top, s);
    double sum = 0;
    for (const double s : step_) sum += std::exp2(s - top);
    return {top, sum};
  }

  // Unslices each of `candidates` (sliced indices, a copy: it may be this model's own list),
  // latest first, whose removal leaves `holds(*this)` true; returns the ones unsliced.
  template <class Holds> std::vector<Index> unslice_unneeded(std::vector<Index> candidates, Holds&& holds) {
    std::vector<Index> dropped;
    for (auto it = candidates.rbegin(); it != candidates.rend(); ++it) {
      unslice(*it);
      if (holds(*this)) {
        dropped.push_back(*it);
      } else {
        slice(*it);
      }
    }
    return dropped;
  }

  void slice(Index i) { shift(i, -1); }
  void unslice(Index i) { shift(i, +1); }

 private:
  void shift(Index i, int sign) {
    const double wi = w_[static_cast<std::size_t>(i)];
    for (const Index s : in_step_[static_cast<std::size_t>(i)]) step_[static_cast<std::size_t>(s)] += sign * wi;
    for (const Index s : in_result_[static_cast<std::size_t>(i)]) size_[static_cast<std::size_t>(s)] += sign * wi;
    is_sliced_[static_cast<std::size_t>(i)] = static_cast<char>(sign < 0);
    log2_slices_ -= sign * wi;
    if (sign < 0) {
      sliced_.push_back(i);
    } else {
      sliced_.erase(std::find(sliced_.begin(), sliced_.end(), i));
    }
    // The exact count, recomputed (a division would not undo a saturated product).
    count_ = 1;
    for (const Index k : sliced_) count_ = saturating_product(count_, static_cast<std::uint64_t>(dimensions_[static_cast<std::size_t>(k)]));
  }

  std::vector<double> w_;
  std::vector<std::int64_t> dimensions_;
  std::vector<std::vector<Index>> in_step_, in_result_;
  std::vector<double> step_, size_;
  std::vector<char> is_sliced_;
  std::vector<Index> sliced_;
  double log2_slices_ = 0;
  std::uint64_t count_ = 1;
};

// One greedy run on `model` towards `target`: while it is not met, slice the candidate (an
// index of an intermediate above the width; once the width is met, any sliceable index) of the
// smallest log2 total F plus temperature x Gumbel noise; then unslice, latest first, the indices
// this run added that the target no longer needs.
inline void greedy_slices(SliceModel& model, const SliceTarget& target, const std::vector<char>& sliceable, double temperature,
                          Rng& rng) {
  const std::size_t before = model.sliced_indices().size();
  while (!model.meets(target)) {
    const double width = model.log2_width();
    std::vector<Index> candidates;
    if (width > target.max_log2_width + width_tolerance) {
      for (const Index i : model.indices_above(target.max_log2_width))
        if (sliceable[static_cast<std::size_t>(i)]) candidates.push_back(i);
    } else {
      for (std::size_t i = 0; i < sliceable.size(); ++i)
        if (sliceable[i] && !model.sliced(static_cast<Index>(i)))
          candidates.push_back(static_cast<Index>(i));
    }
    // check_slice_target rules this out; a guard against an inconsistent target.
    require(!candidates.empty(), "slicing", "no index is left to slice, yet the target is not met");
    const auto [top, sum] = model.step_scale();
    Index pick = -1;
    double best = std::numeric_limits<double>::infinity();
    for (const Index i : candidates) {
      double score = model.log2_total_with(i, top, sum);
      if (temperature > 0) {
        const double u = uniform01(rng);
        score -= temperature * -std::log(-std::log(u > 0 ? u : 0x1p-60));
      }
      if (score < best) {
        best = score;
        pick = i;
      }
    }
    model.slice(pick);
  }
  const std::vector<Index> added(model.sliced_indices().begin() + static_cast<std::ptrdiff_t>(before), model.sliced_indices().end());
  model.unslice_unneeded(added, [&](const SliceModel& m) { return m.meets(target); });
}

// The best of `repeats` greedy runs from `model` (the first without noise): the lowest log2
// total F, then the lowest width. Returns the model of the winning run.
inline SliceModel best_greedy_slices(const SliceModel& model, const SliceTarget& target, const std::vector<char>& sliceable,
                                     const SliceFinderParameters& parameters, Rng& rng) {
  SliceModel best = model;
  bool have = false;
  for (Index r = 0; r < parameters.repeats; ++r) {
    SliceModel run = model;
    greedy_slices(run, target, sliceable, r == 0 ? 0.0 : parameters.temperature, rng);
    const double total = run.log2_total(), best_total = best.log2_total();
    if (!have || total < best_total - 1e-12 || (total <= best_total + 1e-12 && run.log2_width() < best.log2_width())) {
      best = std::move(run);
      have = true;
    }
  }
  return best;
}

}  // namespace detail

// cotengra's SliceFinder on a fixed path (see the top of this file): the sliced indices that
// bring `path` within `target` at the least total F found in parameters.repeats greedy runs.
// Throws std::invalid_argument for a bad network, path, target or parameters, and for a target
// no plan can meet (check_slice_target). An inactive target returns the path unsliced.
inline SlicedPlan slice_path(const Network& network, const SsaPath& path, const SliceTarget& target,
                             const SliceFinderParameters& parameters, Rng& rng) {
  check_slice_target(network, target, "slice_path");
  detail::validate_nested(parameters, "slice_path", "parameters");
  validate_ssa_path(network.tensor_count(), path, "slice_path: path");
  const detail::SliceModel start(network, path, {});
  const detail::SliceModel best =
      detail::best_greedy_slices(start, target, detail::sliceable_indices(network, target.slice_outputs), parameters, rng);
  return {path, best.sliced_indices()};
}

// cotengra's slice_and_reconfigure (see the top of this file): rounds of slice_path's selection,
// each to half the current width (or the target), with the subtrees of the tree re-contracted
// for the sliced network between rounds (parameters.subtree_size; 0 = none), until `target`
// holds. The returned plan's path is the reconfigured one. Errors as slice_path.
// The same from a plan already sliced (its slices kept unless the target no longer needs them;
// they must be sliceable under the target).
inline SlicedPlan slice_and_reconfigure(const Network& network, SlicedPlan plan, const SliceTarget& target,
                                        const SliceFinderParameters& parameters, Rng& rng) {
  check_slice_target(network, target, "slice_and_reconfigure");
  detail::validate_nested(parameters, "slice_and_reconfigure", "parameters");
  validate_plan(network, plan, target.slice_outputs, "slice_and_reconfigure: plan");
  const std::vector<char> sliceable = detail::sliceable_indices(network, target.slice_outputs);
  while (true) {
    detail::SliceModel model(network, plan.path, plan.sliced);
    if (model.meets(target)) {
      // The last reconfiguration may have left earlier slices unneeded: unslice them, latest first.
      model.unslice_unneeded(plan.sliced, [&](const detail::SliceModel& m) { return m.meets(target); });
      plan.sliced = model.sliced_indices();
      return plan;
    }
    const double width = model.log2_width();
    SliceTarget round = target;
    if (width > target.max_log2_width + width_tolerance) {
      round.max_log2_width = std::max(target.max_log2_width, std::ceil(width - 1 - width_tolerance));
      round.min_slices = 1;
    }
    plan.sliced = detail::best_greedy_slices(model, round, sliceable, parameters, rng).sliced_indices();
    if (parameters.subtree_size > 0 && network.tensor_count() >= 3) {
      ContractionTree tree(slice_network(network, plan.sliced), plan.path);
      tree.reconfigure({parameters.subtree_size, parameters.reconfigure_passes}, Objective::flops, [] { return false; });
      plan.path = tree.ssa_path();
    }
  }
}

inline SlicedPlan slice_and_reconfigure(const Network& network, const SsaPath& path, const SliceTarget& target,
                                        const SliceFinderParameters& parameters, Rng& rng) {
  validate_ssa_path(network.tensor_count(), path, "slice_and_reconfigure: path");
  return slice_and_reconfigure(network, SlicedPlan{path, {}}, target, parameters, rng);
}

// Slicing inside the annealing (TreeSA's way; cotengra's slice_and_reconfigure re-optimizes
// between slices too): parameters.slicing_anneal.levels times, anneal the tree on the network
// with the current slices (one level of local annealing at that level's inverse temperature,
// the width above target.max_log2_width a penalty of width_weight per log2 unit), then
//   - while the width is above the target, slice one more index every slice_every levels (of
//     the indices of the over-target intermediates, the one that leaves the least total F, as
//     slice_path picks);
//   - once it is met, unslice the slices the tree no longer needs (latest first), note the plan
//     when its total F is the lowest so far, and with swap_slices unslice the slice whose
//     removal widens the least, for the next levels to anneal around (or slice again).
// The tree thus adapts to its slices as they are chosen, instead of slicing a tree built
// without them. The lowest plan noted (or the last, if lower or none was noted) is finished by
// slice_and_reconfigure, so the result meets `target` (width and min_slices) as a hard bound.
// `stop()` cuts the levels short (the finish still runs). Errors as slice_path.
// From a plan already sliced (`start`, its slices sliceable under the target) the walk goes on
// from its tree and slices: find_plan's continuation of its best plan.
template <class Stop>
SlicedPlan anneal_while_slicing(const Network& network, SlicedPlan start, const SliceTarget& target,
                                const SliceFinderParameters& parameters, Rng& rng, Stop&& stop) {
  check_slice_target(network, target, "anneal_while_slicing");
  detail::validate_nested(parameters, "anneal_while_slicing", "parameters");
  validate_plan(network, start, target.slice_outputs, "anneal_while_slicing: plan");
  SlicedPlan plan = std::move(start);
  const LocalAnnealParameters& schedule = parameters.slicing_anneal;
  if (network.tensor_count() >= 3 && schedule.sweeps > 0 && target.max_log2_width < std::numeric_limits<double>::infinity()) {
    const std::vector<char> sliceable = detail::sliceable_indices(network, target.slice_outputs);
    Network sliced = slice_network(network, plan.sliced);
    SlicedPlan best_plan;
    double best_total = 0;
    bool have_best = false;
    for (Index level = 0; level < schedule.levels && !stop(); ++level) {
      ContractionTree tree(sliced, plan.path);
      LocalAnnealParameters one = schedule;
      one.levels = 1;
      one.beta_start = one.beta_end = schedule.beta(level);
      one.width_target = target.max_log2_width;
      tree.local_anneal(rng, one, stop);
      plan.path = tree.ssa_path();
      detail::SliceModel model(network, plan.path, plan.sliced);
      if (model.log2_width() > target.max_log2_width + width_tolerance) {
        if (level % parameters.slice_every != 0) continue;  // time for the tree to adapt to the last slice
        std::vector<Index> candidates;
        for (const Index i : model.indices_above(target.max_log2_width))
          if (sliceable[static_cast<std::size_t>(i)]) candidates.push_back(i);
        if (candidates.empty()) continue;  // check_slice_target rules this out
        const auto [top, sum] = model.step_scale();
        Index pick = candidates.front();
        double best = std::numeric_limits<double>::infinity();
        for (const Index i : candidates) {
          if (const double total = model.log2_total_with(i, top, sum); total < best) {
            best = total;
            pick = i;
          }
        }
        model.slice(pick);
        sliced.dimensions[static_cast<std::size_t>(pick)] = 1;
      } else {
        const auto within_width = [&](const detail::SliceModel& m) { return m.log2_width() <= target.max_log2_width + width_tolerance; };
        for (const Index i : model.unslice_unneeded(model.sliced_indices(), within_width))
          sliced.dimensions[static_cast<std::size_t>(i)] = network.dimensions[static_cast<std::size_t>(i)];
        if (model.meets(target) && (!have_best || model.log2_total() < best_total - 1e-12)) {
          best_plan = {plan.path, model.sliced_indices()};
          best_total = model.log2_total();
          have_best = true;
        }
        if (parameters.swap_slices && !model.sliced_indices().empty() && level + 1 < schedule.levels) {
          // Swap: unslice the slice whose removal widens the least; the next level anneals
          // the tree around it, and slices again if it must.
          Index drop = -1;
          double least = std::numeric_limits<double>::infinity();
          const std::vector<Index> now = model.sliced_indices();
          for (const Index i : now) {
            model.unslice(i);
            const double w = model.log2_width();
            model.slice(i);
            if (w < least) {
              least = w;
              drop = i;
            }
          }
          model.unslice(drop);
          sliced.dimensions[static_cast<std::size_t>(drop)] = network.dimensions[static_cast<std::size_t>(drop)];
        }
      }
      plan.sliced = model.sliced_indices();
    }
    if (have_best) {
      detail::SliceModel last(network, plan.path, plan.sliced);
      if (!last.meets(target) || last.log2_total() > best_total) plan = std::move(best_plan);
    }
  }
  return slice_and_reconfigure(network, std::move(plan), target, parameters, rng);
}

template <class Stop>
SlicedPlan anneal_while_slicing(const Network& network, const SsaPath& path, const SliceTarget& target,
                                const SliceFinderParameters& parameters, Rng& rng, Stop&& stop) {
  validate_ssa_path(network.tensor_count(), path, "anneal_while_slicing: path");
  return anneal_while_slicing(network, SlicedPlan{path, {}}, target, parameters, rng, stop);
}

// Refines a plan that meets `target`: parameters.anneal_rounds times, anneal its tree locally
// on the sliced network (ContractionTree::local_anneal, TreeSA's rotations) with every
// intermediate held within the target width (a hard bound), reconfigure it (kept only where the
// target still holds), unslice the indices the new tree no longer needs, and keep the result when
// its total F is lower. The slices stay those of `plan` or fewer; the target holds throughout.
// `stop()`, checked before every round but the first, ends the rounds early.
template <class Stop>
SlicedPlan anneal_sliced_plan(const Network& network, SlicedPlan plan, const SliceTarget& target,
                              const SliceFinderParameters& parameters, Rng& rng, Stop&& stop) {
  detail::validate_nested(parameters, "anneal_sliced_plan", "parameters");
  validate_plan(network, plan, target.slice_outputs, "anneal_sliced_plan: plan");
  detail::require(meets_target(sliced_cost(network, plan), target), "anneal_sliced_plan", "the plan does not meet the target");
  if (network.tensor_count() < 3) return plan;
  const auto never = [] { return false; };
  double best = detail::SliceModel(network, plan.path, plan.sliced).log2_total();
  for (Index round = 0; round < parameters.anneal_rounds && (round == 0 || !stop()); ++round) {
    ContractionTree tree(slice_network(network, plan.sliced), plan.path);
    LocalAnnealParameters anneal = parameters.anneal;
    anneal.max_log2_size = std::min(anneal.max_log2_size, std::max(target.max_log2_width, tree.log2_width()) + width_tolerance);
    tree.local_anneal(rng, anneal, never);
    SlicedPlan candidate{tree.ssa_path(), plan.sliced};
    if (parameters.subtree_size > 0) {
      tree.reconfigure({parameters.subtree_size, parameters.reconfigure_passes}, Objective::flops, never);
      SlicedPlan reconfigured{tree.ssa_path(), plan.sliced};
      if (detail::SliceModel(network, reconfigured.path, reconfigured.sliced).meets(target)) candidate = std::move(reconfigured);
    }
    detail::SliceModel model(network, candidate.path, candidate.sliced);
    if (!model.meets(target)) continue;
    model.unslice_unneeded(candidate.sliced, [&](const detail::SliceModel& m) { return m.meets(target); });
    if (model.log2_total() < best - 1e-12) {
      best = model.log2_total();
      plan = {std::move(candidate.path), model.sliced_indices()};
    }
  }
  return plan;
}

inline SlicedPlan anneal_sliced_plan(const Network& network, SlicedPlan plan, const SliceTarget& target,
                                     const SliceFinderParameters& parameters, Rng& rng) {
  return anneal_sliced_plan(network, std::move(plan), target, parameters, rng, [] { return false; });
}

}  // namespace kspin::tnco
