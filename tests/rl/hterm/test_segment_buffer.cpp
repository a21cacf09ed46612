// The segment buffer D2 (kspin/rl/hterm/segment_buffer.hpp).
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;

namespace {
SegmentBufferParameters parameters_with(Index k, Index capacity) {
  SegmentBufferParameters p;
  p.segment_length = k;
  p.capacity = capacity;
  return p;
}

// Step t of a stream: observation (t, -t), action (10 t), reward t, behaviour log-probability -t / 100.
void record(SegmentBuffer& buffer, Index stream, int t, bool end = false) {
  Vector<double> observation(2), action(1);
  observation << t, -t;
  action << 10.0 * t;
  record_step(buffer, stream, observation, action, static_cast<double>(t), end, -t / 100.0);
}

std::vector<double> stored_first_rewards(const SegmentBuffer& buffer) {
  std::vector<double> firsts;
  for (Index i = 0; i < buffer.size; ++i) firsts.push_back(buffer.rewards(0, i));
  std::sort(firsts.begin(), firsts.end());
  return firsts;
}
}  // namespace

TEST_CASE("disjoint segments of K steps are formed per stream", "[rl][segments]") {
  SegmentBuffer buffer = make_segment_buffer(parameters_with(3, 10), 1.0, 2, 1, 2);
  for (int t = 1; t <= 7; ++t) {
    record(buffer, 0, t);
    record(buffer, 1, 100 + t);
  }
  CHECK(buffer.size == 4);  // steps 1-3 and 4-6 of each stream
  CHECK(buffer.segments_offered == 4);
  // slot order: stream 0 steps 1-3, stream 1 steps 101-103, stream 0 4-6, stream 1 104-106
  CHECK(buffer.rewards.col(0) == Vector<double>(Eigen::Vector3d(1, 2, 3)));
  CHECK(buffer.rewards.col(3) == Vector<double>(Eigen::Vector3d(104, 105, 106)));
  CHECK(buffer.observations.col(2 * 3 + 1) == Vector<double>(Eigen::Vector2d(5, -5)));
  CHECK(buffer.actions(0, 2 * 3 + 2) == 60.0);
  CHECK(buffer.segment_returns[2] == 15.0);
}

TEST_CASE("stride 1 gives every window and episode ends cut segments unless crossing is allowed", "[rl][segments]") {
  SegmentBufferParameters p = parameters_with(3, 10);
  p.stride = 1;
  SegmentBuffer sliding = make_segment_buffer(p, 1.0, 2, 1, 1);
  for (int t = 1; t <= 6; ++t) record(sliding, 0, t);
  CHECK(stored_first_rewards(sliding) == std::vector<double>{1, 2, 3, 4});

  SegmentBuffer cut = make_segment_buffer(parameters_with(3, 10), 1.0, 2, 1, 1);
  for (int t = 1; t <= 8; ++t) record(cut, 0, t, t == 2);  // the episode ends after step 2
  CHECK(stored_first_rewards(cut) == std::vector<double>{3, 6});

  SegmentBufferParameters crossing = parameters_with(3, 10);
  crossing.cross_episode_ends = true;
  SegmentBuffer across = make_segment_buffer(crossing, 1.0, 2, 1, 1);
  for (int t = 1; t <= 8; ++t) record(across, 0, t, t == 2);
  CHECK(stored_first_rewards(across) == std::vector<double>{1, 4});
}

TEST_CASE("a full buffer keeps the most recent or the highest-return segments", "[rl][segments]") {
  SegmentBuffer recent = make_segment_buffer(parameters_with(2, 2), 1.0, 2, 1, 1);
  for (int t : {5, 5, 1, 1, 3, 3}) record(recent, 0, t);
  CHECK(stored_first_rewards(recent) == std::vector<double>{1, 3});
  SegmentBufferParameters best = parameters_with(2, 2);
  best.selection = SegmentSelection::highest_return;
  SegmentBuffer highest = make_segment_buffer(best, 1.0, 2, 1, 1);
  for (int t : {5, 5, 1, 1, 3, 3, 2, 2}) record(highest, 0, t);
  CHECK(stored_first_rewards(highest) == std::vector<double>{3, 5});
  CHECK(highest.segments_offered == 4);
}

TEST_CASE("sampling is seeded and normalizes rewards as configured", "[rl][segments]") {
  SegmentBufferParameters p = parameters_with(2, 50);
  SegmentBuffer buffer = make_segment_buffer(p, 1.0, 2, 1, 1);
  std::vector<double> all;
  for (int t = 0; t < 40; ++t) {
    record(buffer, 0, (t * 7) % 11 - 3);
    all.push_back((t * 7) % 11 - 3);
  }
  Rng a(1), b(1);
  SegmentBatch first, second;
  sample_segments(buffer, 8, a, first);
  sample_segments(buffer, 8, b, second);
  CHECK(first.rewards == second.rewards);
  CHECK(first.observations.cols() == 16);
  CHECK(first.rewards.rows() == 2);
  // a sampled segment is a stored one: observation (t, -t), action 10 t, reward t
  for (Index j = 0; j < 16; ++j) {
    CHECK(first.actions(0, j) == 10.0 * first.observations(0, j));
    CHECK(first.rewards(j % 2, j / 2) == first.observations(0, j));
    CHECK(first.log_probs(j % 2, j / 2) == -first.observations(0, j) / 100.0);
  }
  buffer.parameters.reward_normalization = RewardNormalization::min_max;
  Rng c(1);
  SegmentBatch scaled;
  sample_segments(buffer, 8, c, scaled);
  CHECK((scaled.rewards - ((first.rewards.array() + 3.0) / 10.0).matrix()).norm() <= 1e-15);
  buffer.parameters.reward_normalization = RewardNormalization::running_std;
  Rng d(1);
  sample_segments(buffer, 8, d, scaled);
  double mean = 0;
  for (double r : all) mean += r / static_cast<double>(all.size());
  double variance = 0;
  for (double r : all) variance += (r - mean) * (r - mean) / static_cast<double>(all.size() - 1);
  CHECK((scaled.rewards - first.rewards / std::sqrt(variance)).norm() <= 1e-12);
  buffer.parameters.reward_normalization = RewardNormalization::running_standardize;
  Rng e(1);
  sample_segments(buffer, 8, e, scaled);
  CHECK((scaled.rewards - ((first.rewards.array() - mean) / std::sqrt(variance)).matrix()).norm() <= 1e-12);
}

TEST_CASE("bad segment buffer input is rejected", "[rl][segments]") {
  SegmentBufferParameters p;
  p.segment_length = 0;
  REQUIRE_INVALID(p.validate(), "SegmentBufferParameters", "segment_length must be >= 1");
  p = {};
  p.stride = 17;
  REQUIRE_INVALID(p.validate(), "stride must lie in [0, segment_length]");
  p = {};
  p.capacity = 0;
  REQUIRE_INVALID(p.validate(), "capacity must be >= 1");
  REQUIRE_INVALID(make_segment_buffer(SegmentBufferParameters{}, 1.0, 2, 1, 0), "make_segment_buffer", "streams must be >= 1");
  SegmentBuffer buffer = make_segment_buffer(parameters_with(2, 4), 1.0, 2, 1, 1);
  Rng rng(0);
  SegmentBatch batch;
  REQUIRE_INVALID(sample_segments(buffer, 1, rng, batch), "sample_segments", "empty");
  const Vector<double> observation = Vector<double>::Zero(2), action = Vector<double>::Zero(1);
  REQUIRE_INVALID(record_step(buffer, 1, observation, action, 0.0, false), "record_step", "stream must lie in [0, 1)");
  REQUIRE_INVALID(record_step(buffer, 0, Vector<double>::Zero(3), action, 0.0, false), "observation must have 2 entries");
  REQUIRE_INVALID(record_step(buffer, 0, observation, Vector<double>::Zero(2), 0.0, false), "action must have 1 entries");
  REQUIRE_INVALID(record_step(buffer, 0, observation, action, std::nan(""), false), "reward is NaN");
  REQUIRE_INVALID(record_step(buffer, 0, observation, action, 0.0, false, std::nan("")), "behaviour_log_prob is NaN");
  record(buffer, 0, 1);
  record(buffer, 0, 2);
  REQUIRE_INVALID(sample_segments(buffer, 0, rng, batch), "count must be >= 1");
}
