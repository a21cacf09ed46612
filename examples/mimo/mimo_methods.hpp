// The methods of kspin-mimo and bench/mimo_table side by side on the same channels: each one's
// mean sum-rate and mean time per channel. Shared by the CLI and the benchmark (not a library
// header: it times things and links NLopt).
#pragma once

#include <kspin/kspin.hpp>
#include <kspin/mimo/slsqp.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace kspin::mimo::programs {

inline const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"mrt",   "zf",    "mmse",        "zf_wf",
                                              "wmmse", "slsqp", "kspin_solve", "kspin_learned"};
  return names;
}

// "wmmse,kspin_solve" -> the names in the canonical order; throws std::invalid_argument naming a bad one.
inline std::vector<std::string> parse_methods(const std::string& list) {
  std::vector<std::string> chosen;
  std::stringstream stream(list);
  for (std::string name; std::getline(stream, name, ',');) {
    if (name.empty()) throw std::invalid_argument("--methods has an empty name in '" + list + "'");
    const auto& all = method_names();
    if (std::find(all.begin(), all.end(), name) == all.end()) {
      std::string known;
      for (const std::string& n : all) known += (known.empty() ? "" : ",") + n;
      throw std::invalid_argument("--methods: unknown method '" + name + "' (known: " + known + ")");
    }
    if (std::find(chosen.begin(), chosen.end(), name) == chosen.end()) chosen.push_back(name);
  }
  if (chosen.empty()) throw std::invalid_argument("--methods needs at least one method");
  std::vector<std::string> ordered;
  for (const std::string& n : method_names()) {
    if (std::find(chosen.begin(), chosen.end(), n) != chosen.end()) ordered.push_back(n);
  }
  return ordered;
}

struct MethodSettings {
  WmmseParameters wmmse;
  SlsqpParameters slsqp;
  KSpinSolveParameters solve;
  LearnedTrainingParameters training;
  std::optional<std::string> load_model;  // kspin_learned: load instead of training
  std::optional<std::string> save_model;  // kspin_learned: save after training
};

struct MethodStats {
  double sum_rate = 0.0;         // mean over the channels
  double seconds = 0.0;          // mean time per channel
  double worst_power_ratio = 0;  // max over channels of Tr(W W^H) / P (<= 1 when feasible)
};

struct Comparison {
  std::map<std::string, MethodStats> methods;
  double training_seconds = 0.0;  // kspin_learned's one-off training (not in its time per channel)
  double learned_objective_before = 0.0;
  double learned_objective_after = 0.0;
};

// Runs every chosen method on `samples` CN(0, 1) channels drawn from `seed` (the learned model
// trains on other channels, from a seed derived from `seed`). Every method is deterministic, so
// a repeated pass gives the same beamformers and only its time differs.
inline Comparison compare_methods(Index antennas, Index users, double snr_db, Index samples, std::uint64_t seed,
                                  const std::vector<std::string>& methods, MethodSettings settings,
                                  Index timing_repetitions = 1, double repeat_below_seconds = 1.0) {
  using Clock = std::chrono::steady_clock;
  const LinkBudget budget = LinkBudget::from_snr_db(snr_db);
  std::mt19937_64 rng(seed);
  std::vector<ComplexMatrix> channels;
  channels.reserve(static_cast<std::size_t>(samples));
  for (Index c = 0; c < samples; ++c) channels.push_back(random_channel(antennas, users, rng));

  Comparison comparison;
  const bool learned = std::find(methods.begin(), methods.end(), "kspin_learned") != methods.end();
  LearnedBeamformer model;
  if (learned) {
    if (settings.load_model) {
      model = load_learned_beamformer(*settings.load_model);
      detail::require(model.antennas == antennas && model.users == users, "kspin-mimo",
                      "the model in '", *settings.load_model, "' is for N = ", model.antennas, ", M = ", model.users,
                      ", not N = ", antennas, ", M = ", users);
      detail::require(std::abs(model.budget.power - budget.power) <= 1e-9 * budget.power, "kspin-mimo", "the model in '",
                      *settings.load_model, "' is for P = ", model.budget.power, ", not P = ", budget.power);
    } else {
      settings.training.seed = seed ^ 0x9e3779b97f4a7c15ULL;  // training channels differ from the test channels
      LearnedTrainingReport report;
      const Clock::time_point start = Clock::now();
      model = train_learned_beamformer(antennas, users, budget, settings.training, &report);
      comparison.training_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      comparison.learned_objective_before = report.initial_objective;
      comparison.learned_objective_after = report.final_objective;
      if (settings.save_model) save_learned_beamformer(model, *settings.save_model);
    }
  }

  WmmseWorkspace wmmse_work;
  LearnedWorkspace learned_work;
  SumRateWorkspace rate_work;
  for (const std::string& name : methods) {
    MethodStats stats;
    double fastest_loop = std::numeric_limits<double>::infinity();
    // A loop over the channels that takes under `repeat_below_seconds` is repeated
    // `timing_repetitions` times and its fastest pass is reported (a preempted call on a shared
    // machine would otherwise dominate the mean of microsecond-scale methods).
    for (Index pass = 0; pass < timing_repetitions; ++pass) {
    stats = MethodStats{};
    for (const ComplexMatrix& channel : channels) {
      ComplexMatrix w;
      const Clock::time_point start = Clock::now();
      if (name == "mrt") {
        w = mrt_beamformer(channel, budget);
      } else if (name == "zf") {
        w = zf_beamformer(channel, budget);
      } else if (name == "mmse") {
        w = mmse_beamformer(channel, budget);
      } else if (name == "zf_wf") {
        w = zf_water_filling_beamformer(channel, budget);
      } else if (name == "wmmse") {
        w = wmmse(channel, budget, settings.wmmse, wmmse_work).beamformer;
      } else if (name == "slsqp") {
        w = slsqp_beamformer(channel, budget, settings.slsqp).beamformer;
      } else if (name == "kspin_solve") {
        w = kspin_solve(channel, budget, settings.solve).beamformer;
      } else {
        w = learned_beamform(model, channel, learned_work).beamformer;
      }
      stats.seconds += std::chrono::duration<double>(Clock::now() - start).count();
      stats.sum_rate += sum_rate(channel, w, budget.noise_variance, rate_work);
      stats.worst_power_ratio = std::max(stats.worst_power_ratio, transmit_power(w) / budget.power);
    }
    fastest_loop = std::min(fastest_loop, stats.seconds);
    if (stats.seconds >= repeat_below_seconds) break;
    }
    stats.seconds = fastest_loop;
    stats.sum_rate /= static_cast<double>(samples);
    stats.seconds /= static_cast<double>(samples);
    comparison.methods[name] = stats;
  }
  return comparison;
}

// Strict parsing of numbers for the programs' flags; errors name the flag.
inline long long parse_integer(const std::string& flag, const std::string& text, long long low, long long high) {
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument(flag + " needs an integer, got '" + text + "'");
  if (value < low || value > high) {
    throw std::invalid_argument(flag + " must lie in [" + std::to_string(low) + ", " + std::to_string(high) +
                                "], got " + text);
  }
  return value;
}

inline double parse_real(const std::string& flag, const std::string& text, double low, double high) {
  const std::optional<double> parsed = internal::parse_finite_number(text);
  if (!parsed) throw std::invalid_argument(flag + " needs a number, got '" + text + "'");
  const double value = *parsed;
  if (value < low || value > high) {
    std::ostringstream range;
    range << flag << " must lie in [" << low << ", " << high << "], got " << text;
    throw std::invalid_argument(range.str());
  }
  return value;
}

}  // namespace kspin::mimo::programs
