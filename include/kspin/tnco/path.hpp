// kspin/tnco/path.hpp - contraction paths in the two forms users exchange:
//   SSA ("static single assignment", cotengra's): the inputs are 0..n-1 and the t-th pairwise
//       contraction creates tensor n + t; a step names the two tensors it contracts by id.
//   linear (opt_einsum's): a list of tensors that shrinks; a step names two positions in the
//       current list, both are removed and the result is appended at the end.
// A complete path of a network of n tensors has n - 1 steps and ends with a single tensor.
#pragma once

#include "kspin/tnco/common.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace kspin::tnco {

using PathStep = std::array<Index, 2>;
// Two distinct types, so that a path cannot be read in the wrong form.
struct SsaPath {
  std::vector<PathStep> steps;  // ids: 0..n-1 the inputs, n + t the result of step t
};
struct LinearPath {
  std::vector<PathStep> steps;  // positions in opt_einsum's shrinking list
};

namespace detail {
// Counts alive ids and finds an id by its rank among the alive ones, in O(log n) each (a
// Fenwick tree). In both path forms the current list is the alive SSA ids in increasing order.
class AliveIds {
 public:
  explicit AliveIds(Index capacity) : tree_(static_cast<std::size_t>(capacity) + 1, 0) {
    while ((Index{1} << (log_ + 1)) <= capacity) ++log_;
  }
  void add(Index id, Index delta) {
    for (std::size_t p = static_cast<std::size_t>(id) + 1; p < tree_.size(); p += p & (~p + 1)) tree_[p] += delta;
  }
  // The number of alive ids < id.
  Index rank(Index id) const {
    Index count = 0;
    for (std::size_t p = static_cast<std::size_t>(id); p > 0; p -= p & (~p + 1)) count += tree_[p];
    return count;
  }
  // The alive id with `rank` alive ids before it (rank < the number alive).
  Index select(Index rank) const {
    std::size_t position = 0;
    for (int step = log_; step >= 0; --step) {
      const std::size_t next = position + (std::size_t{1} << step);
      if (next < tree_.size() && tree_[next] <= rank) {
        position = next;
        rank -= tree_[next];
      }
    }
    return static_cast<Index>(position);
  }

 private:
  std::vector<Index> tree_;
  int log_ = 0;
};
}  // namespace detail

// Throws std::invalid_argument unless `path` is a complete SSA path for `tensor_count` tensors:
// n - 1 steps, each naming two different tensors that exist and were not contracted before.
inline void validate_ssa_path(Index tensor_count, const SsaPath& path, std::string_view where = "SsaPath") {
  detail::require(tensor_count >= 1, where, "the network has no tensors");
  const std::vector<PathStep>& steps = path.steps;
  detail::require(static_cast<Index>(steps.size()) == tensor_count - 1, where, "a complete path of ",
                  tensor_count, " tensors has ", tensor_count - 1, " steps, this one has ", steps.size());
  std::vector<char> used(static_cast<std::size_t>(2 * tensor_count), 0);
  for (std::size_t t = 0; t < steps.size(); ++t) {
    const Index created = tensor_count + static_cast<Index>(t);
    for (const Index id : steps[t]) {
      detail::require(id >= 0 && id < created, where, "step ", t, " names tensor ", id,
                      ", which does not exist yet (ids at that step are 0..", created - 1, ")");
      detail::require(!used[static_cast<std::size_t>(id)], where, "step ", t, " names tensor ", id,
                      ", which an earlier step already contracted");
      used[static_cast<std::size_t>(id)] = 1;
    }
    detail::require(steps[t][0] != steps[t][1], where, "step ", t, " contracts tensor ", steps[t][0], " with itself");
  }
}

// opt_einsum's linear form of a complete SSA path.
inline LinearPath ssa_to_linear(Index tensor_count, const SsaPath& path) {
  validate_ssa_path(tensor_count, path);
  detail::AliveIds alive(2 * tensor_count);
  for (Index i = 0; i < tensor_count; ++i) alive.add(i, 1);
  LinearPath linear;
  linear.steps.reserve(path.steps.size());
  for (std::size_t t = 0; t < path.steps.size(); ++t) {
    const PathStep& step = path.steps[t];
    linear.steps.push_back({alive.rank(step[0]), alive.rank(step[1])});
    alive.add(step[0], -1);
    alive.add(step[1], -1);
    alive.add(tensor_count + static_cast<Index>(t), 1);
  }
  return linear;
}

// The SSA form of a complete linear path; throws std::invalid_argument for a position outside
// the current list, a step with the same position twice, or a path that is not complete.
inline SsaPath linear_to_ssa(Index tensor_count, const LinearPath& path, std::string_view where = "LinearPath") {
  detail::require(tensor_count >= 1, where, "the network has no tensors");
  const std::vector<PathStep>& steps = path.steps;
  detail::require(static_cast<Index>(steps.size()) == tensor_count - 1, where, "a complete path of ",
                  tensor_count, " tensors has ", tensor_count - 1, " steps, this one has ", steps.size());
  detail::AliveIds alive(2 * tensor_count);
  for (Index i = 0; i < tensor_count; ++i) alive.add(i, 1);
  SsaPath ssa;
  ssa.steps.reserve(steps.size());
  for (std::size_t t = 0; t < steps.size(); ++t) {
    const Index current = tensor_count - static_cast<Index>(t);
    for (const Index position : steps[t])
      detail::require(position >= 0 && position < current, where, "step ", t, " names position ", position,
                      ", outside the current list of ", current, " tensors");
    detail::require(steps[t][0] != steps[t][1], where, "step ", t, " names position ", steps[t][0], " twice");
    const PathStep step{alive.select(steps[t][0]), alive.select(steps[t][1])};
    ssa.steps.push_back(step);
    alive.add(step[0], -1);
    alive.add(step[1], -1);
    alive.add(tensor_count + static_cast<Index>(t), 1);
  }
  return ssa;
}

}  // namespace kspin::tnco
