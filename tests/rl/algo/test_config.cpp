// Tests for kspin/rl/algo/config.hpp: `key = value` files applied to parameter structs.
#include "rl/algo/support.hpp"
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <sstream>

using namespace kspin;
using namespace kspin::rl;

namespace {
ConfigFile parse(const std::string& text) {
  std::istringstream in(text);
  return parse_config(in, "test.cfg");
}
}  // namespace

TEST_CASE("a config file sets the fields it names and leaves the others", "[rl][config]") {
  PpoParameters p;
  apply_config(p, parse("# comment\n\nlearning_rate = 1e-3   # trailing comment\nhidden = 8, 4\nactivation=relu\n"
                        "normalize_observations = false\nsegment_selection = highest_return\nh_correction = clipped_importance\n"));
  CHECK(p.learning_rate == 1e-3);
  CHECK(p.hidden == std::vector<Index>{8, 4});
  CHECK(p.activation == Activation::relu);
  CHECK_FALSE(p.normalize_observations);
  CHECK(p.h_term.buffer.selection == SegmentSelection::highest_return);
  CHECK(p.h_term.correction == OffPolicyCorrection::clipped_importance);
  CHECK(p.epochs == PpoParameters{}.epochs);
  apply_config(p, parse("hidden = none\n"));
  CHECK(p.hidden.empty());
}

TEST_CASE("format_config writes every field back in a form apply_config reads", "[rl][config]") {
  PpoParameters p;
  p.learning_rate = 0.1 + 0.2;  // not a short decimal: needs all 17 digits
  p.hidden = {3, 5, 7};
  p.h_term.buffer.reward_normalization = RewardNormalization::running_standardize;
  p.clip_value_loss = false;
  const std::string text = format_config(p);
  PpoParameters q;
  apply_config(q, parse(text));
  CHECK(format_config(q) == text);
  CHECK(q.learning_rate == p.learning_rate);
  CHECK(q.hidden == p.hidden);
  CHECK(q.h_term.buffer.reward_normalization == RewardNormalization::running_standardize);
  CHECK_FALSE(q.clip_value_loss);
  CHECK(text.find("segment_reward_normalization = running_standardize\n") != std::string::npos);
  CHECK(text.find("clip_value_loss = false\n") != std::string::npos);
  CHECK(format_config(q) != format_config(PpoParameters{}));
}

TEST_CASE("malformed config files name the file, the line and the key", "[rl][config]") {
  PpoParameters p;
  REQUIRE_INVALID(parse("learning_rate 3\n"), "test.cfg:1", "expected `key = value`");
  REQUIRE_INVALID(parse("\n = 3\n"), "test.cfg:2", "key before '=' is empty");
  REQUIRE_INVALID(parse("epochs =\n"), "test.cfg:1", "'epochs' has no value");
  REQUIRE_INVALID(parse("epochs = 2\nepochs = 3\n"), "test.cfg:2", "given twice", "line 1");
  REQUIRE_INVALID(apply_config(p, parse("epoch = 2\n")), "test.cfg:1", "unknown key 'epoch'", "known keys", "epochs");
  REQUIRE_INVALID(apply_config(p, parse("epochs = 2.5\n")), "test.cfg:1", "bad value '2.5'", "'epochs'", "an integer");
  REQUIRE_INVALID(apply_config(p, parse("gamma = nan\n")), "bad value 'nan'", "'gamma'", "a finite number");
  REQUIRE_INVALID(apply_config(p, parse("gamma = 0.9x\n")), "bad value '0.9x'");
  REQUIRE_INVALID(apply_config(p, parse("clip_value_loss = yes\n")), "true or false");
  REQUIRE_INVALID(apply_config(p, parse("hidden = 64,,64\n")), "'hidden'", "comma-separated");
  REQUIRE_INVALID(apply_config(p, parse("activation = sigmoid\n")), "'activation'", "one of identity, tanh, relu");
  // a value of the right type that validate() refuses: the file and the field are named
  REQUIRE_INVALID(apply_config(p, parse("gamma = 1.5\n")), "test.cfg", "PpoParameters", "gamma");
  REQUIRE_INVALID(apply_config(p, parse("h_lambda = -1\n")), "test.cfg", "PpoParameters: h_term: HTermParameters",
                  "lambda");
  REQUIRE_INVALID(apply_config(p, parse("segment_stride = 99\n")), "test.cfg",
                  "PpoParameters: h_term: HTermParameters: buffer: SegmentBufferParameters", "stride");
  // a file that cannot be opened is an I/O failure, not bad input
  REQUIRE_RUNTIME_ERROR(read_config("/nonexistent/kspin.cfg"), "/nonexistent/kspin.cfg", "cannot open");
}

// The keys, in their order (format_config's text is what an output directory's config.cfg is
// compared with on resume); every key of bench/configs/*.cfg is among them. The H-term has no
// discount key: it uses `gamma`.
TEST_CASE("the config keys of PPO, DDPG and the runner", "[rl][config]") {
  PpoParameters ppo;
  CHECK(config_keys(ppo) ==
        "hidden, activation, environments, steps_per_environment, minibatch_size, epochs, learning_rate, "
        "anneal_learning_rate, adam_epsilon, gamma, gae_lambda, clip_range, clip_value_loss, value_clip_range, "
        "value_coefficient, entropy_coefficient, max_gradient_norm, normalize_advantages, normalize_observations, "
        "observation_clip, scale_rewards, reward_clip, initial_log_std, use_h_term, h_lambda, h_segments, "
        "h_correction, h_ratio_clip, segment_length, segment_capacity, segment_stride, segment_selection, "
        "segment_cross_episode_ends, segment_reward_normalization");
  DdpgParameters ddpg;
  CHECK(config_keys(ddpg) ==
        "actor_hidden, critic_hidden, hidden_activation, actor_output_gain, critic_output_gain, actor_learning_rate, "
        "critic_learning_rate, gamma, tau, batch_size, critic_max_grad_norm, actor_max_grad_norm, environments, "
        "steps_per_iteration, warmup_steps, updates_per_step, noise_std, replay_capacity, use_per, per_alpha, per_beta0, "
        "per_epsilon, use_h_term, h_lambda, h_segments, h_delta, h_correction, h_ratio_clip, segment_length, "
        "segment_capacity, segment_stride, segment_selection, segment_cross_episode_ends, segment_reward_normalization");
  RunParameters run;
  CHECK(config_keys(run) == "steps, evaluation_episodes, evaluations");
  // the shared keys reach the same fields in both
  const char* shared = "use_h_term = true\nh_lambda = 0.5\nh_segments = 7\nh_correction = none\n"
                       "h_ratio_clip = 3\nsegment_length = 5\nsegment_capacity = 50\nsegment_stride = 2\n"
                       "segment_selection = highest_return\nsegment_cross_episode_ends = true\n"
                       "segment_reward_normalization = min_max\n";
  apply_config(ppo, parse(shared));
  apply_config(ddpg, parse(shared));
  for (const HTermParameters* h : {&ppo.h_term, &ddpg.h_term}) {
    CHECK(h->enabled);
    CHECK(h->lambda == 0.5);
    CHECK(h->segments_per_update == 7);
    CHECK(h->correction == OffPolicyCorrection::none);
    CHECK(h->ratio_clip == 3);
  }
  for (const SegmentBufferParameters* s : {&ppo.h_term.buffer, &ddpg.h_term.buffer}) {
    CHECK(s->segment_length == 5);
    CHECK(s->capacity == 50);
    CHECK(s->stride == 2);
    CHECK(s->selection == SegmentSelection::highest_return);
    CHECK(s->cross_episode_ends);
    CHECK(s->reward_normalization == RewardNormalization::min_max);
  }
  // the discount keys of other versions get a message that says what to do
  REQUIRE_INVALID(apply_config(ppo, parse("h_gamma = 0.99\n")), "test.cfg:1", "'h_gamma' is not a setting",
                  "discount with the agent's `gamma` (remove the line)");
  REQUIRE_INVALID(apply_config(ddpg, parse("segment_gamma = 0.99\n")), "'segment_gamma' is not a setting");
  REQUIRE_INVALID(apply_config(ppo, parse("h_delta = 0.3\n")), "unknown key 'h_delta'");  // DDPG's own
  // and both round-trip
  PpoParameters ppo_again;
  apply_config(ppo_again, parse(format_config(ppo)));
  CHECK(format_config(ppo_again) == format_config(ppo));
  DdpgParameters ddpg_again;
  apply_config(ddpg_again, parse(format_config(ddpg)));
  CHECK(format_config(ddpg_again) == format_config(ddpg));
}
