// examples/mujoco/task_choice.hpp - kspin-mujoco's choice of environment: --task T, or
// --model FILE.xml --body NAME (your own MJCF model, the named body's forward speed rewarded).
//
// What is chosen is recorded in <out>/config.cfg ("task = T", or "model = /absolute/path" and
// "body = NAME"), and `evaluate` and `--resume` compare the run's record with the command line.
// config.cfg is `key = value` lines (kspin/rl/algo/config.hpp: '#' starts a comment, blanks
// around a value are trimmed), so a path or body name with '#', a line break or leading or
// trailing blanks would read back as another one: such names are refused here, by name, before
// anything runs. tests/fuzz/mujoco_targets.cpp checks the record reads back as the choice.
#pragma once

#include "mujoco_tasks.hpp"

#include <kspin/core/cli.hpp>

#include <filesystem>
#include <string>
#include <string_view>

namespace kspin_mujoco {

// Whether `value` reads back from a config.cfg line `key = value` as itself.
inline bool recordable_in_config(std::string_view value) {
  if (value.empty()) return false;
  for (const char c : value)
    if (c == '#' || c == '\n' || c == '\r' || c == '\0') return false;
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  return !blank(value.front()) && !blank(value.back());
}

struct TaskChoice {
  std::string task, model, body;

  // Takes --task, --model and --body; false for any other flag.
  bool parse(const std::string& flag, kspin::cli::ArgumentCursor& arguments) {
    if (flag == "--task") {
      task = arguments.value_of(flag);
      if (find_task(task)) return true;
      kspin::cli::bad_argument("--task must be swimmer, hopper, walker2d, halfcheetah, ant or humanoid, got '" + task +
                               "'");
    }
    if (flag == "--model") {
      model = arguments.value_of(flag);
      if (model.empty()) kspin::cli::bad_argument("--model needs a file name, got ''");
      return true;
    }
    if (flag == "--body") {
      body = arguments.value_of(flag);
      if (body.empty()) kspin::cli::bad_argument("--body needs a body name, got ''");
      return true;
    }
    return false;
  }

  // The whole choice: one of --task or --model, and --body with --model.
  void check() const {
    if (task.empty() && model.empty()) kspin::cli::bad_argument("needs --task or --model");
    if (!task.empty() && !model.empty()) kspin::cli::bad_argument("--task and --model exclude each other");
    if (!model.empty() && body.empty())
      kspin::cli::bad_argument("--model needs --body NAME (the body whose forward speed is rewarded)");
    if (model.empty() && !body.empty()) kspin::cli::bad_argument("--body goes with --model");
  }

  // For the commands that record the choice in <out>/config.cfg or compare it with a record
  // (train, evaluate): check(), and names config.cfg can hold.
  void check_recordable() const {
    check();
    if (model.empty()) return;
    if (!recordable_in_config(recorded_model()))
      kspin::cli::bad_argument("--model: the path '" + recorded_model() +
                               "' has '#', a line break or blanks at an end, which <out>/config.cfg cannot record; "
                               "move or link the model to a path without them");
    if (!recordable_in_config(body))
      kspin::cli::bad_argument("--body: the name '" + body +
                               "' has '#', a line break or blanks at an end, which <out>/config.cfg cannot record; "
                               "rename the body in the model");
  }

  // The model's path as config.cfg records it and evaluate compares it: absolute, normalized.
  std::string recorded_model() const { return std::filesystem::absolute(model).lexically_normal().string(); }

  // The lines naming the environment in <out>/config.cfg.
  std::string config_lines() const {
    if (!task.empty()) return "task = " + task + "\n";
    return "model = " + recorded_model() + "\nbody = " + body + "\n";
  }
};

}  // namespace kspin_mujoco
