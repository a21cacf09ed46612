// Fuzz targets of the MuJoCo adapter example (examples/mujoco/), built where MuJoCo is: its
// handling of --task / --model / --body and its `env_*` config keys, up to the point where
// MuJoCo's own XML parser takes over (the model text itself is MuJoCo's to parse and is not
// fuzzed here). See targets.hpp.
#include "targets.hpp"

#include "task_choice.hpp"

#include <kspin/core/cli.hpp>
#include <kspin/rl/algo/train_program.hpp>
#include <kspin/rl/rl.hpp>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace kspin::fuzz {
namespace {

namespace mj = kspin_mujoco;

std::string recorded_value(const rl::ConfigFile& file, std::string_view key) {
  for (const rl::ConfigEntry& e : file.entries)
    if (e.key == key) return e.value;
  return "";
}

// The bytes are a command line after `kspin-mujoco train`, one argument per NUL-separated piece
// (argv cannot hold NUL), parsed as kspin-mujoco parses it. Where it parses: config.cfg's lines
// for the choice read back as the same task, model path and body (what evaluate and --resume
// compare), and a --body is looked up in the embedded Hopper model as make_custom_task does for
// a model file: either refused by name or found as exactly that body.
void mujoco_task_choice(std::string_view bytes) {
  std::vector<std::string> pieces{"kspin-mujoco", "train"};
  std::size_t start = 0;
  while (start <= bytes.size()) {
    const std::size_t end = std::min(bytes.find('\0', start), bytes.size());
    pieces.emplace_back(bytes.substr(start, end - start));
    start = end + 1;
  }
  std::vector<char*> argv;
  for (std::string& piece : pieces) argv.push_back(piece.data());
  argv.push_back(nullptr);

  rl::program::TrainOptions options;
  mj::TaskChoice choice;
  rl::program::parse_train_arguments(static_cast<int>(pieces.size()), argv.data(), 2, options,
                                     [&](const std::string& flag, cli::ArgumentCursor& arguments) {
                                       return choice.parse(flag, arguments);
                                     });
  choice.check_recordable();
  KSPIN_FUZZ_CHECK(choice.task.empty() != choice.model.empty());

  std::istringstream lines(choice.config_lines());
  // a choice check_recordable() accepts makes lines that parse
  const rl::ConfigFile record = own_output([&] { return rl::parse_config(lines, "config.cfg"); });
  KSPIN_FUZZ_CHECK(recorded_value(record, "task") == choice.task);
  if (!choice.task.empty()) {
    KSPIN_FUZZ_CHECK(mj::find_task(choice.task).has_value());
    KSPIN_FUZZ_CHECK(record.entries.size() == 1);
    return;
  }
  KSPIN_FUZZ_CHECK(record.entries.size() == 2);
  KSPIN_FUZZ_CHECK(recorded_value(record, "model") == choice.recorded_model());
  KSPIN_FUZZ_CHECK(recorded_value(record, "body") == choice.body);

  const mj::Model hopper = mj::task_model(mj::Task::hopper);  // compiled once
  try {
    const mj::MujocoParameters custom = mj::make_custom_task(hopper, choice.body, "custom:fuzz");
    KSPIN_FUZZ_CHECK(custom.forward_body_id >= 1 && custom.forward_body_id < hopper->nbody);
    const char* name = mj_id2name(hopper.get(), mjOBJ_BODY, custom.forward_body_id);
    KSPIN_FUZZ_CHECK(name != nullptr && choice.body == name);
    custom.validate();
  } catch (const std::invalid_argument& refused) {
    // an unknown body: the message names it and lists the model's bodies
    KSPIN_FUZZ_CHECK(std::strstr(refused.what(), "no body named") != nullptr);
  }
}

// The `env_*` keys of a kspin-mujoco config, applied to a task's parameters as kspin-mujoco
// does (the first byte picks one of the six tasks, the rest is the file), validated, written
// with format_config and read back: the same text again.
void mujoco_config(std::string_view bytes) {
  if (bytes.empty()) return;
  constexpr mj::Task tasks[] = {mj::Task::swimmer,      mj::Task::hopper, mj::Task::walker2d,
                                mj::Task::half_cheetah, mj::Task::ant,    mj::Task::humanoid};
  const mj::Task task = tasks[static_cast<unsigned char>(bytes[0]) % 6];
  std::istringstream in{std::string(bytes.substr(1))};
  const rl::ConfigFile file = rl::parse_config(in, "fuzz.cfg");
  mj::MujocoParameters env = mj::make_task(task);
  rl::apply_config(env, file, [](std::string_view key) { return !mj::is_environment_key(key); });
  env.validate();
  const std::string text = rl::format_config(env);
  std::istringstream again(text);
  mj::MujocoParameters back = mj::make_task(task);
  own_output([&] { rl::apply_config(back, rl::parse_config(again, "round trip")); });
  KSPIN_FUZZ_CHECK(rl::format_config(back) == text);
}

}  // namespace

void add_mujoco_targets(std::vector<NamedTarget>& targets) {
  targets.push_back({"mujoco_task_choice", mujoco_task_choice});
  targets.push_back({"mujoco_config", mujoco_config});
}

}  // namespace kspin::fuzz
