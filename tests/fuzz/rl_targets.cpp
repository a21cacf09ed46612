// Fuzz target of kspin/rl/algo/config.hpp: the `key = value` configuration files of kspin-rl and
// kspin-mujoco, applied to PPO's and DDPG's parameters. See targets.hpp.
#include "targets.hpp"

#include <kspin/rl/rl.hpp>

#include <sstream>
#include <string>

namespace kspin::fuzz {
namespace {

// A file that applies is validated (a bad value is refused by name, as kspin-rl does), written
// with format_config and read back: the same text again.
template <class Parameters> void config_round_trip(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  const rl::ConfigFile file = rl::parse_config(in, "fuzz");
  Parameters parameters;
  rl::apply_config(parameters, file);
  parameters.validate();
  const std::string text = rl::format_config(parameters);
  std::istringstream again(text);
  Parameters back;
  rl::apply_config(back, rl::parse_config(again, "round trip"));
  KSPIN_FUZZ_CHECK(rl::format_config(back) == text);
}

void rl_config_ppo(std::string_view bytes) { config_round_trip<rl::PpoParameters>(bytes); }
void rl_config_ddpg(std::string_view bytes) { config_round_trip<rl::DdpgParameters>(bytes); }

}  // namespace

void add_rl_targets(std::vector<NamedTarget>& targets) {
  targets.insert(targets.end(), {{"rl_config_ppo", rl_config_ppo}, {"rl_config_ddpg", rl_config_ddpg}});
}

}  // namespace kspin::fuzz
