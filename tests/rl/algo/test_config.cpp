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
  CHECK(p.segments.selection == SegmentSelection::highest_return);
  CHECK(p.h_term.correction == OffPolicyCorrection::clipped_importance);
  CHECK(p.epochs == PpoParameters{}.epochs);
  apply_config(p, parse("hidden = none\n"));
  CHECK(p.hidden.empty());
}

TEST_CASE("format_config writes every field back in a form apply_config reads", "[rl][config]") {
  PpoParameters p;
  p.learning_rate = 0.1 + 0.2;  // not a short decimal: needs all 17 digits
  p.hidden = {3, 5, 7};
  p.segments.reward_normalization = RewardNormalization::running_standardize;
  p.clip_value_loss = false;
  const std::string text = format_config(p);
  PpoParameters q;
  apply_config(q, parse(text));
  CHECK(format_config(q) == text);
  CHECK(q.learning_rate == p.learning_rate);
  CHECK(q.hidden == p.hidden);
  CHECK(q.segments.reward_normalization == RewardNormalization::running_standardize);
  CHECK(text.find("segment_reward_normalization = running_standardize\n") != std::string::npos);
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
  REQUIRE_INVALID(apply_config(p, parse("h_lambda = -1\n")), "test.cfg", "HTermParameters", "lambda");
  REQUIRE_INVALID(read_config("/nonexistent/kspin.cfg"), "/nonexistent/kspin.cfg", "cannot open");
}
