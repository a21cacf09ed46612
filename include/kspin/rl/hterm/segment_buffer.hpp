// kspin/rl/hterm/segment_buffer.hpp - the segment buffer D2 of Sec. 3.2 / Sec. 4: length-K pieces
// of collected experience (observations, actions, rewards) from which the H-term's Monte Carlo
// gradient (Eq. 5) is estimated.
//
// The paper fixes K = 16 and |D2| = 1000 segments and leaves the rest open; these are options:
//   selection            - which segments D2 keeps once full: the most recent (a FIFO replay
//                          buffer: the paper's literal "replay buffer D2"), or the highest
//                          discounted segment return sum_k gamma^k R_k.
//   cross_episode_ends   - whether a segment may run over an episode end into the next episode
//                          (default no: an episode end discards the partial segment).
//   stride               - steps between the starts of consecutive segments of one stream
//                          (default K: disjoint segments; 1: every window).
//   reward_normalization - applied to the rewards of a sampled batch: none (the paper's literal
//                          Eq. 5), min-max over the buffer's rewards, or division by the running
//                          standard deviation of every reward recorded (PPO's reward scaling), or
//                          running_standardize: (R - running mean) / running std. Subtracting a
//                          constant b from every reward changes H^ by b sum_k gamma^k, which does
//                          not depend on the policy, so Eq. 5's expected gradient is unchanged:
//                          a baseline that only removes variance (with all-negative rewards, as in
//                          Pendulum, the plain estimator pushes the log-probability of every
//                          sampled action down).
// Every step also keeps the log-probability of its action under the policy that took it, for
// the off-policy correction of kspin/rl/hterm/h_gradient.hpp.
// Steps arrive per stream (one stream per environment copy) through record_step(); a sampled batch
// has the estimator's layout (kspin/core/estimator.hpp): rewards K x N', observations and actions
// with column i K + j = step j of segment i.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace kspin::rl {

enum class SegmentSelection { most_recent, highest_return };
enum class RewardNormalization { none, min_max, running_std, running_standardize };

struct SegmentBufferParameters {
  Index segment_length = 16;  // K (Table 4), >= 1
  Index capacity = 1000;      // segments kept (Sec. 4: 1000), >= 1
  Index stride = 0;           // steps between segment starts in one stream, in [1, K]; 0 means K
  SegmentSelection selection = SegmentSelection::most_recent;
  bool cross_episode_ends = false;
  RewardNormalization reward_normalization = RewardNormalization::none;

  Index effective_stride() const { return stride == 0 ? segment_length : stride; }

  void validate() const {
    constexpr const char* where = "SegmentBufferParameters";
    detail::require(segment_length >= 1, where, "segment_length must be >= 1, got ", segment_length);
    detail::require(capacity >= 1, where, "capacity must be >= 1, got ", capacity);
    detail::require(stride >= 0 && stride <= segment_length, where, "stride must lie in [0, segment_length], got ", stride);
  }
};

// The last steps of one stream that do not form a full segment yet.
struct SegmentStaging {
  Matrix<double> observations;  // observation_size x K
  Matrix<double> actions;       // action_size x K
  Vector<double> rewards;       // K
  Vector<double> log_probs;     // K: log mu(a | s) of the behaviour policy
  Index count = 0;
};

struct SegmentBuffer {
  SegmentBufferParameters parameters;
  double gamma = 0.99;           // the agent's discount: of the segment returns (highest_return)
  Index observation_size = 0;
  Index action_size = 0;
  Matrix<double> observations;   // observation_size x (K capacity); segment i: columns [i K, i K + K)
  Matrix<double> actions;        // action_size x (K capacity)
  Matrix<double> rewards;        // K x capacity
  Matrix<double> log_probs;      // K x capacity: behaviour log-probabilities
  Vector<double> segment_returns;  // sum_k gamma^k R_k per stored segment
  Index size = 0;                // segments stored
  Index next = 0;                // most_recent: the slot written next
  std::vector<SegmentStaging> staging;  // one per stream
  std::uint64_t segments_offered = 0;   // complete segments formed so far
  // running reward statistics (Welford) for RewardNormalization::running_std
  double reward_count = 0, reward_mean = 0, reward_m2 = 0;
};

// A batch of N' segments in the estimator's layout.
struct SegmentBatch {
  Matrix<double> observations;  // observation_size x (K N')
  Matrix<double> actions;       // action_size x (K N')
  Matrix<double> rewards;       // K x N' (normalized as the buffer's parameters say)
  Matrix<double> log_probs;     // K x N': log mu(a | s) recorded with each step
};

// `gamma` is the agent's discount (the one of Eq. 5's weights too), in (0, 1].
inline SegmentBuffer make_segment_buffer(const SegmentBufferParameters& parameters, double gamma,
                                         Index observation_size, Index action_size, Index streams) {
  parameters.validate();
  constexpr const char* where = "make_segment_buffer";
  detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
  detail::require(observation_size >= 1 && action_size >= 1, where, "observation_size and action_size must be >= 1");
  detail::require(streams >= 1, where, "streams must be >= 1, got ", streams);
  const Index k = parameters.segment_length;
  SegmentBuffer buffer;
  buffer.parameters = parameters;
  buffer.gamma = gamma;
  buffer.observation_size = observation_size;
  buffer.action_size = action_size;
  buffer.observations = Matrix<double>::Zero(observation_size, k * parameters.capacity);
  buffer.actions = Matrix<double>::Zero(action_size, k * parameters.capacity);
  buffer.rewards = Matrix<double>::Zero(k, parameters.capacity);
  buffer.log_probs = Matrix<double>::Zero(k, parameters.capacity);
  buffer.segment_returns = Vector<double>::Zero(parameters.capacity);
  buffer.staging.resize(static_cast<std::size_t>(streams));
  for (SegmentStaging& s : buffer.staging) {
    s.observations = Matrix<double>::Zero(observation_size, k);
    s.actions = Matrix<double>::Zero(action_size, k);
    s.rewards = Vector<double>::Zero(k);
    s.log_probs = Vector<double>::Zero(k);
  }
  return buffer;
}

namespace detail {

inline void store_segment(SegmentBuffer& buffer, const SegmentStaging& staging) {
  const SegmentBufferParameters& p = buffer.parameters;
  const Index k = p.segment_length;
  double segment_return = 0, discount = 1;
  for (Index j = 0; j < k; ++j, discount *= buffer.gamma) segment_return += discount * staging.rewards[j];
  Index slot = -1;
  if (p.selection == SegmentSelection::most_recent) {
    slot = buffer.next;
    buffer.next = (buffer.next + 1) % p.capacity;
  } else if (buffer.size < p.capacity) {
    slot = buffer.size;
  } else {
    Index lowest = 0;
    buffer.segment_returns.head(buffer.size).minCoeff(&lowest);
    if (segment_return > buffer.segment_returns[lowest]) slot = lowest;
  }
  ++buffer.segments_offered;
  if (slot < 0) return;
  buffer.observations.middleCols(slot * k, k) = staging.observations;
  buffer.actions.middleCols(slot * k, k) = staging.actions;
  buffer.rewards.col(slot) = staging.rewards;
  buffer.log_probs.col(slot) = staging.log_probs;
  buffer.segment_returns[slot] = segment_return;
  buffer.size = std::min(buffer.size + 1, p.capacity);
}

inline void drop_oldest(SegmentStaging& staging, Index steps) {
  const Index keep = staging.count - steps;
  if (keep > 0) {
    // move the newest `keep` steps to the front (left to right: no overlap problem)
    for (Index j = 0; j < keep; ++j) {
      staging.observations.col(j) = staging.observations.col(j + steps);
      staging.actions.col(j) = staging.actions.col(j + steps);
      staging.rewards[j] = staging.rewards[j + steps];
      staging.log_probs[j] = staging.log_probs[j + steps];
    }
  }
  staging.count = std::max<Index>(keep, 0);
}

}  // namespace detail

// Records one step of `stream`: the observation the action was taken in, the action, the reward,
// whether the episode ended with this step (terminated or truncated) and log mu(a | s) of the
// policy that acted (only read by the off-policy correction). Forms a segment every `stride`
// steps once K steps are staged.
inline void record_step(SegmentBuffer& buffer, Index stream, const InVector<double>& observation,
                        const InVector<double>& action, double reward, bool episode_end,
                        double behaviour_log_prob = 0.0) {
  constexpr const char* where = "record_step";
  detail::require(stream >= 0 && stream < static_cast<Index>(buffer.staging.size()), where, "stream must lie in [0, ",
                  buffer.staging.size(), "), got ", stream);
  detail::require(observation.size() == buffer.observation_size, where, "observation must have ",
                  buffer.observation_size, " entries, got ", observation.size());
  detail::require(action.size() == buffer.action_size, where, "action must have ", buffer.action_size,
                  " entries, got ", action.size());
  detail::require_finite(observation, where, "observation");
  detail::require_finite(action, where, "action");
  detail::require_finite_scalar(reward, where, "reward");
  detail::require_finite_scalar(behaviour_log_prob, where, "behaviour_log_prob");
  SegmentStaging& staging = buffer.staging[static_cast<std::size_t>(stream)];
  staging.observations.col(staging.count) = observation;
  staging.actions.col(staging.count) = action;
  staging.rewards[staging.count] = reward;
  staging.log_probs[staging.count] = behaviour_log_prob;
  ++staging.count;
  // Welford's running mean and variance of the rewards
  buffer.reward_count += 1;
  const double delta = reward - buffer.reward_mean;
  buffer.reward_mean += delta / buffer.reward_count;
  buffer.reward_m2 += delta * (reward - buffer.reward_mean);
  if (staging.count == buffer.parameters.segment_length) {
    detail::store_segment(buffer, staging);
    detail::drop_oldest(staging, buffer.parameters.effective_stride());
  }
  if (episode_end && !buffer.parameters.cross_episode_ends) staging.count = 0;
}

// Draws `count` stored segments uniformly with replacement and writes them, with normalized
// rewards, into `batch` (resized as needed).
inline void sample_segments(const SegmentBuffer& buffer, Index count, Rng& rng, SegmentBatch& batch) {
  constexpr const char* where = "sample_segments";
  detail::require(buffer.size >= 1, where, "the segment buffer is empty");
  detail::require(count >= 1, where, "count must be >= 1, got ", count);
  const Index k = buffer.parameters.segment_length;
  batch.observations.resize(buffer.observation_size, k * count);
  batch.actions.resize(buffer.action_size, k * count);
  batch.rewards.resize(k, count);
  batch.log_probs.resize(k, count);
  for (Index i = 0; i < count; ++i) {
    const Index slot = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(buffer.size)));
    batch.observations.middleCols(i * k, k) = buffer.observations.middleCols(slot * k, k);
    batch.actions.middleCols(i * k, k) = buffer.actions.middleCols(slot * k, k);
    batch.rewards.col(i) = buffer.rewards.col(slot);
    batch.log_probs.col(i) = buffer.log_probs.col(slot);
  }
  switch (buffer.parameters.reward_normalization) {
    case RewardNormalization::none: break;
    case RewardNormalization::min_max: {
      const double low = buffer.rewards.leftCols(buffer.size).minCoeff();
      const double high = buffer.rewards.leftCols(buffer.size).maxCoeff();
      if (high > low) {
        batch.rewards = ((batch.rewards.array() - low) / (high - low)).matrix();
      } else {
        batch.rewards.setZero();
      }
      break;
    }
    case RewardNormalization::running_std:
    case RewardNormalization::running_standardize: {
      const double variance = buffer.reward_count > 1 ? buffer.reward_m2 / (buffer.reward_count - 1) : 0.0;
      const double scale = std::sqrt(variance);
      if (buffer.parameters.reward_normalization == RewardNormalization::running_standardize)
        batch.rewards.array() -= buffer.reward_mean;
      if (scale > 0) batch.rewards /= scale;
      break;
    }
  }
}

}  // namespace kspin::rl
