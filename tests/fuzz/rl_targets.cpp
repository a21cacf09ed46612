// Fuzz targets of kspin/rl: the `key = value` configuration files of kspin-rl and kspin-mujoco
// (algo/config.hpp), applied to PPO's and DDPG's parameters; the checkpoints a training resumes
// from (algo/checkpoint.hpp, state_io.hpp), of a small PPO+H and DDPG+H trainer on Pendulum; and
// the evaluation log a finished seed is read back from (algo/runner.hpp). See targets.hpp.
#include "targets.hpp"

#include <kspin/rl/rl.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <unistd.h>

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
  own_output([&] { rl::apply_config(back, rl::parse_config(again, "round trip")); });
  KSPIN_FUZZ_CHECK(rl::format_config(back) == text);
}

void rl_config_ppo(std::string_view bytes) { config_round_trip<rl::PpoParameters>(bytes); }
void rl_config_ddpg(std::string_view bytes) { config_round_trip<rl::DdpgParameters>(bytes); }

// Readers of files take paths: the bytes go to a file of this process's own, removed again when
// the input is done with (also when it was refused).
struct ScratchFile {
  std::filesystem::path path;
  explicit ScratchFile(const char* name)
      : path(std::filesystem::temp_directory_path() /
             ("kspin-fuzz-" + std::to_string(static_cast<long long>(::getpid())) + "-" + name)) {}
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};
void write_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  KSPIN_FUZZ_CHECK(static_cast<bool>(out));
}
std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The trainers whose checkpoints are fuzzed: small, with the H-term on (its segment buffer and
// staging are records too) and, for DDPG, a replay buffer.
rl::PpoParameters checkpoint_ppo() {
  rl::PpoParameters p;
  p.hidden = {4};
  p.environments = 2;
  p.steps_per_environment = 8;
  p.minibatch_size = 8;
  p.epochs = 1;
  p.h_term.enabled = true;
  p.h_term.buffer.segment_length = 4;
  p.h_term.buffer.capacity = 3;
  p.h_term.segments_per_update = 2;
  return p;
}
rl::DdpgParameters checkpoint_ddpg() {
  rl::DdpgParameters p;
  p.actor_hidden = {4};
  p.critic_hidden = {4};
  p.batch_size = 4;
  p.environments = 2;
  p.steps_per_iteration = 12;
  p.warmup_steps = 8;
  p.replay_capacity = 10;
  p.h_term.enabled = true;
  p.h_term.segments_per_update = 2;
  p.h_term.buffer.segment_length = 3;
  p.h_term.buffer.capacity = 3;
  return p;
}
template <class Trainer> Trainer checkpoint_trainer();
template <> rl::PpoTrainer<rl::PendulumParameters> checkpoint_trainer() {
  return rl::make_ppo_trainer(rl::PendulumParameters{}, checkpoint_ppo(), 3);
}
template <> rl::DdpgTrainer<rl::PendulumParameters> checkpoint_trainer() {
  return rl::make_ddpg_trainer(rl::PendulumParameters{}, checkpoint_ddpg(), 3);
}

// A checkpoint that loads into the trainer (every record's name, type and shape as its
// configuration expects, the counters in range, nothing after the end marker) is written again:
// the same bytes.
template <class Trainer> void checkpoint_round_trip(std::string_view bytes, const char* kind) {
  const ScratchFile input("checkpoint.bin"), again("again.bin");
  write_bytes(input.path, bytes);
  Trainer trainer = checkpoint_trainer<Trainer>();
  {
    rl::CheckpointReader in(input.path.string(), kind);
    rl::load_state(in, trainer);
    in.finish();
  }
  {
    rl::CheckpointWriter out(again.path.string(), kind);
    rl::save_state(out, trainer);
    out.commit();
  }
  KSPIN_FUZZ_CHECK(read_bytes(again.path) == bytes);
}
void rl_checkpoint_ppo(std::string_view bytes) {
  checkpoint_round_trip<rl::PpoTrainer<rl::PendulumParameters>>(bytes, "fuzz ppo");
}
void rl_checkpoint_ddpg(std::string_view bytes) {
  checkpoint_round_trip<rl::DdpgTrainer<rl::PendulumParameters>>(bytes, "fuzz ddpg");
}
// The seed corpus: each trainer's checkpoint after one training iteration.
template <class Trainer> std::string checkpoint_seed(const char* kind) {
  Trainer trainer = checkpoint_trainer<Trainer>();
  rl::train_iteration(trainer);
  const ScratchFile seed("seed.bin");
  {
    rl::CheckpointWriter out(seed.path.string(), kind);
    rl::save_state(out, trainer);
    out.commit();
  }
  return read_bytes(seed.path);
}
std::string rl_checkpoint_ppo_seed() { return checkpoint_seed<rl::PpoTrainer<rl::PendulumParameters>>("fuzz ppo"); }
std::string rl_checkpoint_ddpg_seed() { return checkpoint_seed<rl::DdpgTrainer<rl::PendulumParameters>>("fuzz ddpg"); }

// An evaluation log (evaluations.csv of a seed's directory) that reads is written again row by
// row and read back: the same records, to the bit.
void rl_evaluations(std::string_view bytes) {
  const ScratchFile input("evaluations.csv"), again("evaluations-again.csv");
  write_bytes(input.path, bytes);
  const std::vector<rl::EvaluationRecord> records = rl::detail::read_evaluations(input.path);
  std::string text = rl::detail::evaluations_header;
  for (const rl::EvaluationRecord& r : records) text += rl::detail::format_evaluation_row(r);
  write_bytes(again.path, text);
  const std::vector<rl::EvaluationRecord> back = own_output([&] { return rl::detail::read_evaluations(again.path); });
  KSPIN_FUZZ_CHECK(back.size() == records.size());
  std::string text_back = rl::detail::evaluations_header;
  for (const rl::EvaluationRecord& r : back) text_back += rl::detail::format_evaluation_row(r);
  KSPIN_FUZZ_CHECK(text_back == text);
}

// A seed's result.cfg (read back by a rerun: runner.hpp's read_finished_seed) beside a fixed
// evaluation log: where it reads, write_finished_seed writes it again and the copy reads back as
// the same result (seconds to the 10 digits written).
struct ScratchDirectory {
  std::filesystem::path path;
  explicit ScratchDirectory(const char* name)
      : path(std::filesystem::temp_directory_path() /
             ("kspin-fuzz-" + std::to_string(static_cast<long long>(::getpid())) + "-" + name)) {
    std::filesystem::create_directories(path);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};
constexpr const char* result_evaluations = "environment_steps,mean_return,std_return,goal_fraction,episodes\n"
                                           "200,-250.5,10,0,3\n400,-123.25,4.5,0.5,3\n";
void rl_result(std::string_view bytes) {
  const ScratchDirectory input("result"), again("result-again");
  const rl::detail::SeedFiles files(input.path), files_again(again.path);
  write_bytes(files.evaluations_csv, result_evaluations);
  write_bytes(files_again.evaluations_csv, result_evaluations);
  write_bytes(files.done, bytes);
  const rl::SeedResult result = rl::detail::read_finished_seed(files, 1);
  KSPIN_FUZZ_CHECK(result.final_evaluation.mean_return == -123.25);
  rl::detail::write_finished_seed(files_again, result);
  const rl::SeedResult back = own_output([&] { return rl::detail::read_finished_seed(files_again, 1); });
  KSPIN_FUZZ_CHECK(back.environment_steps == result.environment_steps);
  KSPIN_FUZZ_CHECK(back.episodes == result.episodes);
  KSPIN_FUZZ_CHECK(back.status == result.status);
  KSPIN_FUZZ_CHECK(back.status != Status::non_finite || !back.divergence.empty());
  KSPIN_FUZZ_CHECK(result.divergence.empty() || back.divergence == result.divergence);
  KSPIN_FUZZ_CHECK(std::abs(back.seconds - result.seconds) <= 1e-9 * std::max(1.0, result.seconds));
}

}  // namespace

void add_rl_targets(std::vector<NamedTarget>& targets) {
  targets.insert(targets.end(), {{"rl_config_ppo", rl_config_ppo},
                                 {"rl_config_ddpg", rl_config_ddpg},
                                 {"rl_checkpoint_ppo", rl_checkpoint_ppo, rl_checkpoint_ppo_seed},
                                 {"rl_checkpoint_ddpg", rl_checkpoint_ddpg, rl_checkpoint_ddpg_seed},
                                 {"rl_evaluations", rl_evaluations},
                                 {"rl_result", rl_result}});
}

}  // namespace kspin::fuzz
