// kspin/rl/algo/replay.hpp - the replay buffer of off-policy learners (DDPG's D1, Sec. 4), with
// uniform or prioritized sampling (PER, Schaul et al. 2016, proportional variant).
//
// A transition is (s, a, r, s', terminated). A truncated episode is NOT terminal: its s' is the
// last observation of the episode (VectorEnvironment::final_observations), which a learner
// bootstraps from; only `terminated` stops the bootstrap. The buffer is a ring of `capacity`
// slots: once full, each new transition overwrites the oldest.
//
// Prioritized sampling. Slot i has priority p_i = (|delta_i| + eps)^alpha (delta_i its last TD
// error); a new transition gets the largest priority seen so far (1 before any update). A batch
// of B is drawn by splitting the total mass sum_j p_j into B equal segments and drawing one
// point uniformly in each (stratified), P(i) = p_i / sum_j p_j. Importance weights
//     w_i = (N P(i))^-beta / max_j (N P(j))^-beta = (p_i / min_j p_j)^-beta
// correct the bias; beta is annealed linearly from beta0 to 1 over training (replay_beta()).
// The sums and minima live in a complete binary tree over a power-of-two number of leaves; a
// node always holds f(left, right) recomputed from its children (never a running delta), so the
// tree is a function of the leaves alone (a checkpoint stores the leaves and rebuilds it).
#pragma once

#include "kspin/rl/algo/checkpoint.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace kspin::rl {

struct ReplayParameters {
  Index capacity = 1000000;  // transitions kept (Table 4: 10^6), >= 1
  bool prioritized = true;   // PER (Schaul et al. 2016) instead of uniform sampling
  double alpha = 0.6;        // priority exponent, >= 0 (0: uniform); Schaul et al.'s 0.6
  double beta0 = 0.4;        // initial importance exponent, in [0, 1]; Schaul et al.'s 0.4
  double epsilon = 1e-6;     // added to |delta| so that no priority is 0, > 0

  void validate() const {
    constexpr const char* where = "ReplayParameters";
    detail::require(capacity >= 1, where, "capacity must be >= 1, got ", capacity);
    detail::require(std::isfinite(alpha) && alpha >= 0, where, "alpha must be finite and >= 0, got ", alpha);
    detail::require(std::isfinite(beta0) && beta0 >= 0 && beta0 <= 1, where, "beta0 must lie in [0, 1], got ", beta0);
    detail::require(std::isfinite(epsilon) && epsilon > 0, where, "epsilon must be finite and > 0, got ", epsilon);
  }
};

// ---------------------------------------------------------------- sum / min tree
// Node 1 is the root, node n has children 2n and 2n + 1, leaf i is node leaves + i.
struct SumTree {
  Index leaves = 0;  // a power of two >= capacity
  Vector<double> sum;  // 2 leaves entries (entry 0 unused)
  Vector<double> min;  // +inf over unused leaves
};

inline SumTree make_sum_tree(Index capacity) {
  detail::require(capacity >= 1, "make_sum_tree", "capacity must be >= 1, got ", capacity);
  SumTree tree;
  tree.leaves = 1;
  while (tree.leaves < capacity) tree.leaves *= 2;
  tree.sum = Vector<double>::Zero(2 * tree.leaves);
  tree.min = Vector<double>::Constant(2 * tree.leaves, std::numeric_limits<double>::infinity());
  return tree;
}

inline double tree_total(const SumTree& tree) { return tree.sum[1]; }
inline double tree_min(const SumTree& tree) { return tree.min[1]; }
inline double tree_priority(const SumTree& tree, Index leaf) { return tree.sum[tree.leaves + leaf]; }

// Sets leaf `leaf` to priority p (finite, >= 0) and recomputes its ancestors.
inline void set_priority(SumTree& tree, Index leaf, double priority) {
  constexpr const char* where = "set_priority";
  detail::require(leaf >= 0 && leaf < tree.leaves, where, "leaf must lie in [0, ", tree.leaves, "), got ", leaf);
  detail::require(std::isfinite(priority) && priority >= 0, where, "priority must be finite and >= 0, got ", priority);
  Index node = tree.leaves + leaf;
  tree.sum[node] = priority;
  tree.min[node] = priority;
  for (node /= 2; node >= 1; node /= 2) {
    tree.sum[node] = tree.sum[2 * node] + tree.sum[2 * node + 1];
    tree.min[node] = std::min(tree.min[2 * node], tree.min[2 * node + 1]);
  }
}

// The leaf i with prefix(i) <= mass < prefix(i) + p_i, prefix(i) = sum_{j<i} p_j, for mass in
// [0, total); a mass at or past the total (rounding) gives the last leaf of positive priority.
inline Index find_prefix(const SumTree& tree, double mass) {
  Index node = 1;
  while (node < tree.leaves) {
    const double left = tree.sum[2 * node];
    if (mass < left || tree.sum[2 * node + 1] <= 0) {
      node = 2 * node;
    } else {
      mass -= left;
      node = 2 * node + 1;
    }
  }
  return node - tree.leaves;
}

// ---------------------------------------------------------------- the buffer
struct ReplayBuffer {
  ReplayParameters parameters;
  Index observation_size = 0;
  Index action_size = 0;
  Matrix<double> observations;       // observation_size x capacity
  Matrix<double> actions;            // action_size x capacity
  Vector<double> rewards;            // capacity
  Matrix<double> next_observations;  // observation_size x capacity
  Vector<double> terminated;         // capacity: 1 terminal, 0 otherwise (also truncated)
  Index size = 0;                    // transitions stored
  Index next = 0;                    // the slot written next
  SumTree tree;                      // priorities (prioritized only)
  double max_priority = 1;           // the largest p_i seen, given to new transitions
};

// A sampled minibatch (sized by sample_replay, reused afterwards without allocating).
struct ReplaySample {
  Matrix<double> observations;       // observation_size x B
  Matrix<double> actions;            // action_size x B
  Vector<double> rewards;            // B
  Matrix<double> next_observations;  // observation_size x B
  Vector<double> terminated;         // B
  Vector<double> weights;            // B: importance weights w_i (1 when uniform)
  std::vector<Index> indices;        // B: the slots, for update_priorities
};

inline ReplayBuffer make_replay_buffer(const ReplayParameters& parameters, Index observation_size, Index action_size) {
  parameters.validate();
  detail::require(observation_size >= 1 && action_size >= 1, "make_replay_buffer",
                  "observation_size and action_size must be >= 1");
  ReplayBuffer buffer;
  buffer.parameters = parameters;
  buffer.observation_size = observation_size;
  buffer.action_size = action_size;
  const Index c = parameters.capacity;
  buffer.observations = Matrix<double>::Zero(observation_size, c);
  buffer.actions = Matrix<double>::Zero(action_size, c);
  buffer.rewards = Vector<double>::Zero(c);
  buffer.next_observations = Matrix<double>::Zero(observation_size, c);
  buffer.terminated = Vector<double>::Zero(c);
  if (parameters.prioritized) buffer.tree = make_sum_tree(c);
  return buffer;
}

// beta after `progress` of training (progress in [0, 1], clamped): beta0 + (1 - beta0) progress.
inline double replay_beta(const ReplayParameters& parameters, double progress) {
  const double t = std::clamp(progress, 0.0, 1.0);
  return parameters.beta0 + (1.0 - parameters.beta0) * t;
}

// Stores (s, a, r, s', terminated) in the next slot (overwriting the oldest once full).
inline void add_transition(ReplayBuffer& buffer, const InVector<double>& observation, const InVector<double>& action,
                           double reward, const InVector<double>& next_observation, bool terminated) {
  constexpr const char* where = "add_transition";
  detail::require(observation.size() == buffer.observation_size && next_observation.size() == buffer.observation_size,
                  where, "observation and next_observation must have ", buffer.observation_size, " entries");
  detail::require(action.size() == buffer.action_size, where, "action must have ", buffer.action_size, " entries, got ",
                  action.size());
  detail::require_finite(observation, where, "observation");
  detail::require_finite(action, where, "action");
  detail::require_finite(next_observation, where, "next_observation");
  detail::require_finite_scalar(reward, where, "reward");
  const Index slot = buffer.next;
  buffer.observations.col(slot) = observation;
  buffer.actions.col(slot) = action;
  buffer.rewards[slot] = reward;
  buffer.next_observations.col(slot) = next_observation;
  buffer.terminated[slot] = terminated ? 1.0 : 0.0;
  if (buffer.parameters.prioritized) set_priority(buffer.tree, slot, buffer.max_priority);
  buffer.next = (slot + 1) % buffer.parameters.capacity;
  buffer.size = std::min(buffer.size + 1, buffer.parameters.capacity);
}

// Draws `count` transitions (with replacement): uniformly, or by stratified prioritized sampling
// with importance exponent beta in [0, 1]. Resizes `sample` only when its shape changes.
inline void sample_replay(const ReplayBuffer& buffer, Index count, double beta, Rng& rng, ReplaySample& sample) {
  constexpr const char* where = "sample_replay";
  detail::require(buffer.size >= 1, where, "the replay buffer is empty");
  detail::require(count >= 1, where, "count must be >= 1, got ", count);
  detail::require(std::isfinite(beta) && beta >= 0 && beta <= 1, where, "beta must lie in [0, 1], got ", beta);
  if (sample.observations.rows() != buffer.observation_size || sample.observations.cols() != count) {
    sample.observations.resize(buffer.observation_size, count);
    sample.actions.resize(buffer.action_size, count);
    sample.rewards.resize(count);
    sample.next_observations.resize(buffer.observation_size, count);
    sample.terminated.resize(count);
    sample.weights.resize(count);
  }
  sample.indices.resize(static_cast<std::size_t>(count));
  const bool prioritized = buffer.parameters.prioritized;
  const double total = prioritized ? tree_total(buffer.tree) : 0.0;
  const double segment = total / static_cast<double>(count);
  const double smallest = prioritized ? tree_min(buffer.tree) : 1.0;
  for (Index b = 0; b < count; ++b) {
    Index slot = 0;
    if (prioritized) {
      slot = find_prefix(buffer.tree, (static_cast<double>(b) + uniform01(rng)) * segment);
      slot = std::min(slot, buffer.size - 1);
      // w_i = (N P(i))^-beta / max_j (N P(j))^-beta = (p_i / p_min)^-beta
      sample.weights[b] = std::pow(tree_priority(buffer.tree, slot) / smallest, -beta);
    } else {
      slot = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(buffer.size)));
      sample.weights[b] = 1.0;
    }
    sample.indices[static_cast<std::size_t>(b)] = slot;
    sample.observations.col(b) = buffer.observations.col(slot);
    sample.actions.col(b) = buffer.actions.col(slot);
    sample.rewards[b] = buffer.rewards[slot];
    sample.next_observations.col(b) = buffer.next_observations.col(slot);
    sample.terminated[b] = buffer.terminated[slot];
  }
}

// After a learning step: p_i = (|delta_i| + eps)^alpha for the sampled slots (no-op when uniform).
inline void update_priorities(ReplayBuffer& buffer, const std::vector<Index>& indices, const InVector<double>& td_errors) {
  constexpr const char* where = "update_priorities";
  detail::require(td_errors.size() == static_cast<Index>(indices.size()), where, "td_errors must have ", indices.size(),
                  " entries (one per index), got ", td_errors.size());
  detail::require_finite(td_errors, where, "td_errors");
  if (!buffer.parameters.prioritized) return;
  for (std::size_t b = 0; b < indices.size(); ++b) {
    const Index slot = indices[b];
    detail::require(slot >= 0 && slot < buffer.size, where, "index ", slot, " is not a stored transition");
    const double priority =
        std::pow(std::abs(td_errors[static_cast<Index>(b)]) + buffer.parameters.epsilon, buffer.parameters.alpha);
    set_priority(buffer.tree, slot, priority);
    buffer.max_priority = std::max(buffer.max_priority, priority);
  }
}

// The buffer's contents under records "<prefix>..." (only the stored columns, and the leaf
// priorities from which load_replay rebuilds the tree), for a trainer's save_state.
inline void save_replay(CheckpointWriter& out, const ReplayBuffer& buffer, const std::string& prefix) {
  const Index n = buffer.size;
  out.write(prefix + "size", static_cast<std::int64_t>(n));
  out.write(prefix + "next", static_cast<std::int64_t>(buffer.next));
  out.write(prefix + "max_priority", buffer.max_priority);
  out.write(prefix + "observations", buffer.observations.leftCols(n));
  out.write(prefix + "actions", buffer.actions.leftCols(n));
  out.write(prefix + "rewards", buffer.rewards.head(n));
  out.write(prefix + "next_observations", buffer.next_observations.leftCols(n));
  out.write(prefix + "terminated", buffer.terminated.head(n));
  if (buffer.parameters.prioritized) out.write(prefix + "priorities", buffer.tree.sum.segment(buffer.tree.leaves, n));
}

// Restores what save_replay wrote into a buffer made with the same parameters and sizes.
inline void load_replay(CheckpointReader& in, ReplayBuffer& buffer, const std::string& prefix) {
  std::int64_t n = 0, next = 0;
  in.read(prefix + "size", n);
  in.read(prefix + "next", next);
  detail::require(n >= 0 && n <= buffer.parameters.capacity && next >= 0 && next < buffer.parameters.capacity,
                  "load_replay", "the checkpoint's replay size ", n, " does not fit capacity ", buffer.parameters.capacity);
  buffer.size = static_cast<Index>(n);
  buffer.next = static_cast<Index>(next);
  in.read(prefix + "max_priority", buffer.max_priority);
  Eigen::Block<Matrix<double>, Eigen::Dynamic, Eigen::Dynamic, true> observations = buffer.observations.leftCols(buffer.size);
  Eigen::Block<Matrix<double>, Eigen::Dynamic, Eigen::Dynamic, true> actions = buffer.actions.leftCols(buffer.size);
  Eigen::VectorBlock<Vector<double>> rewards = buffer.rewards.head(buffer.size);
  Eigen::Block<Matrix<double>, Eigen::Dynamic, Eigen::Dynamic, true> next_observations = buffer.next_observations.leftCols(buffer.size);
  Eigen::VectorBlock<Vector<double>> terminated = buffer.terminated.head(buffer.size);
  in.read_into(prefix + "observations", observations);
  in.read_into(prefix + "actions", actions);
  in.read_into(prefix + "rewards", rewards);
  in.read_into(prefix + "next_observations", next_observations);
  in.read_into(prefix + "terminated", terminated);
  if (buffer.parameters.prioritized) {
    Vector<double> priorities;
    in.read(prefix + "priorities", priorities, buffer.size);
    buffer.tree = make_sum_tree(buffer.parameters.capacity);
    for (Index i = 0; i < buffer.size; ++i) set_priority(buffer.tree, i, priorities[i]);
  }
}

}  // namespace kspin::rl
