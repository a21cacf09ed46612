// kspin/mimo/methods.hpp - every beamforming method of Table 12 (App. F) by name, and a
// side-by-side comparison on the same seeded channels: each method's mean sum-rate (Eq. 23) and
// mean time per channel. Used by kspin-mimo and bench/mimo_table.
//
// The SLSQP baseline is there only when kspin is built with NLopt: the program links kspin::slsqp,
// which defines KSPIN_WITH_NLOPT=1 (and then this header includes kspin/mimo/slsqp.hpp, hence
// <nlopt.h>). Without it, "slsqp" is not in method_names() and asking for it is bad input. For the
// same reason kspin/mimo/mimo.hpp does not include this header.
#pragma once

#include "kspin/core/clock.hpp"
#include "kspin/core/interrupt.hpp"
#include "kspin/mimo/common.hpp"
#include "kspin/mimo/mimo.hpp"

#if defined(KSPIN_WITH_NLOPT) && KSPIN_WITH_NLOPT
#include "kspin/mimo/slsqp.hpp"
#define KSPIN_MIMO_HAS_SLSQP 1
#else
#define KSPIN_MIMO_HAS_SLSQP 0
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace kspin::mimo {

// Whether this build has the SLSQP baseline (NLopt).
inline constexpr bool has_slsqp = KSPIN_MIMO_HAS_SLSQP != 0;

// The message for "slsqp" in a build without NLopt.
inline constexpr const char* slsqp_unavailable = "slsqp needs kspin built with NLopt (KSPIN_WITH_NLOPT)";

// Every method of this build, in the canonical order of the tables.
inline const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all{"mrt", "zf", "mmse", "zf_wf", "wmmse"};
    if (has_slsqp) all.emplace_back("slsqp");
    all.emplace_back("kspin_solve");
    all.emplace_back("kspin_learned");
    return all;
  }();
  return names;
}

namespace detail {
inline bool is_method(const std::string& name) {
  const std::vector<std::string>& all = method_names();
  return std::find(all.begin(), all.end(), name) != all.end();
}

// Throws std::invalid_argument for a name that is not a method of this build.
inline void require_method(const std::string& name, const std::string& where) {
  if (is_method(name)) return;
  if (name == "slsqp") fail(where, slsqp_unavailable);
  std::string known;
  for (const std::string& n : method_names()) known += (known.empty() ? "" : ",") + n;
  fail(where, "unknown method '", name, "' (known: ", known, ")");
}
}  // namespace detail

// "wmmse,kspin_solve" -> the names in the canonical order, duplicates dropped; throws
// std::invalid_argument naming a bad or unavailable one ("--methods: unknown method 'foo' ...").
inline std::vector<std::string> parse_methods(const std::string& list) {
  constexpr const char* where = "--methods";
  std::vector<std::string> chosen;
  std::stringstream stream(list);
  for (std::string name; std::getline(stream, name, ',');) {
    detail::require(!name.empty(), where, "has an empty name in '", list, "'");
    detail::require_method(name, where);
    if (std::find(chosen.begin(), chosen.end(), name) == chosen.end()) chosen.push_back(name);
  }
  detail::require(!chosen.empty(), where, "needs at least one method");
  std::vector<std::string> ordered;
  for (const std::string& n : method_names()) {
    if (std::find(chosen.begin(), chosen.end(), n) != chosen.end()) ordered.push_back(n);
  }
  return ordered;
}

struct MethodSettings {
  WmmseParameters wmmse;
#if KSPIN_MIMO_HAS_SLSQP
  SlsqpParameters slsqp;
#endif
  KSpinSolveParameters solve;
  LearnedTrainingParameters training;      // its seed is replaced by one derived from the comparison's
  std::optional<std::string> load_model;  // kspin_learned: load instead of training
  std::optional<std::string> save_model;  // kspin_learned: save after training

  void validate() const {
    constexpr const char* where = "MethodSettings";
    detail::validate_nested(wmmse, where, "wmmse");
#if KSPIN_MIMO_HAS_SLSQP
    detail::validate_nested(slsqp, where, "slsqp");
#endif
    detail::validate_nested(solve, where, "solve");
    detail::validate_nested(training, where, "training");
  }

  // SLSQP's time limit per channel (0 = none); without NLopt, "slsqp needs kspin built with NLopt".
  void set_slsqp_max_seconds([[maybe_unused]] double seconds) {
#if KSPIN_MIMO_HAS_SLSQP
    slsqp.max_seconds = seconds;
#else
    detail::fail("--slsqp-max-seconds", slsqp_unavailable);
#endif
  }
};

struct MethodStats {
  double sum_rate = 0.0;           // mean over the channels
  double seconds = 0.0;            // mean time per channel
  double worst_power_ratio = 0.0;  // max over channels of Tr(W W^H) / P (<= 1 when feasible)
  Index channels = 0;              // channels solved: all of them, unless an interrupt came
};

struct Comparison {
  std::map<std::string, MethodStats> methods;
  double training_seconds = 0.0;  // kspin_learned's one-off training (not in its time per channel)
  double learned_objective_before = 0.0;
  double learned_objective_after = 0.0;
  // interrupted: an interrupt (Ctrl-C, kspin/core/interrupt.hpp) ended it at the next channel (or
  // Adam iteration of the training); `methods` then holds those that solved at least one channel,
  // each over the channels it solved.
  Status status = Status::completed;
};

// The seed of the learned model's training channels for a comparison seeded `seed` (another
// stream than the test channels').
constexpr std::uint64_t training_seed(std::uint64_t seed) { return mix_seed(seed, 1); }

// Runs every chosen method on `samples` CN(0, 1) channels drawn by random_channel from
// kspin::Rng(seed) (the learned model trains on channels from training_seed(seed)). Every method
// is deterministic, so a repeated pass gives the same beamformers and only its time differs: a
// method whose pass over the channels takes under `repeat_below_seconds` is run
// `timing_repetitions` times and its fastest pass reported (a preempted call on a shared machine
// would otherwise dominate the mean of microsecond-scale methods).
// Errors: bad sizes or settings, an unknown method, a loaded model for another N, M or P, a
// load_model or save_model without kspin_learned or both at once: std::invalid_argument; a model
// file that cannot be read or written: std::runtime_error.
inline Comparison compare_methods(Index antennas, Index users, double snr_db, Index samples, std::uint64_t seed,
                                  const std::vector<std::string>& methods, MethodSettings settings,
                                  Index timing_repetitions = 1, double repeat_below_seconds = 1.0) {
  constexpr const char* where = "compare_methods";
  detail::require(antennas >= 1 && users >= 1, where, "antennas and users must be >= 1, got ", antennas, " and ",
                  users);
  detail::require(samples >= 1, where, "samples must be >= 1, got ", samples);
  detail::require(timing_repetitions >= 1, where, "timing_repetitions must be >= 1, got ", timing_repetitions);
  detail::require(!methods.empty(), where, "methods must not be empty");
  for (const std::string& name : methods) detail::require_method(name, where);
  settings.validate();
  const bool learned = std::find(methods.begin(), methods.end(), "kspin_learned") != methods.end();
  // Either would otherwise be ignored without a word
  detail::require(learned || (!settings.load_model && !settings.save_model), where,
                  "load_model and save_model apply to kspin_learned, which methods leave out");
  detail::require(!settings.load_model || !settings.save_model, where,
                  "load_model and save_model exclude each other (a loaded model is not trained again)");
  const LinkBudget budget = LinkBudget::from_snr_db(snr_db);
  Rng rng(seed);
  std::vector<ComplexMatrix> channels;
  channels.reserve(static_cast<std::size_t>(samples));
  for (Index c = 0; c < samples; ++c) channels.push_back(random_channel(antennas, users, rng));

  Comparison comparison;
  LearnedBeamformer model;
  if (learned) {
    if (settings.load_model) {
      model = load_learned_beamformer(*settings.load_model);
      detail::require(model.antennas == antennas && model.users == users, where, "the model in '",
                      *settings.load_model, "' is for N = ", model.antennas, ", M = ", model.users, ", not N = ",
                      antennas, ", M = ", users);
      detail::require(std::abs(model.budget.power - budget.power) <= 1e-9 * budget.power, where, "the model in '",
                      *settings.load_model, "' is for P = ", model.budget.power, ", not P = ", budget.power);
    } else {
      settings.training.seed = training_seed(seed);  // training channels differ from the test channels
      LearnedTrainingReport report;
      const Stopwatch training;
      model = train_learned_beamformer(antennas, users, budget, settings.training, &report);
      if (report.status == Status::interrupted) comparison.status = Status::interrupted;
      comparison.training_seconds = training.elapsed_s();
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
    for (Index pass = 0; pass < timing_repetitions; ++pass) {
      if (pass > 0 && interrupt_requested()) {  // the earlier, whole pass stands
        comparison.status = Status::interrupted;
        break;
      }
      MethodStats run;
      for (const ComplexMatrix& channel : channels) {
        if (interrupt_requested()) {
          comparison.status = Status::interrupted;
          break;
        }
        ComplexMatrix w;
        const Stopwatch solving;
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
#if KSPIN_MIMO_HAS_SLSQP
        } else if (name == "slsqp") {
          w = slsqp_beamformer(channel, budget, settings.slsqp).beamformer;
#endif
        } else if (name == "kspin_solve") {
          w = kspin_solve(channel, budget, settings.solve).beamformer;
        } else {
          w = learned_beamform(model, channel, learned_work).beamformer;
        }
        run.seconds += solving.elapsed_s();
        run.sum_rate += sum_rate(channel, w, budget.noise_variance, rate_work);
        run.worst_power_ratio = std::max(run.worst_power_ratio, transmit_power(w) / budget.power);
        ++run.channels;
      }
      if (run.channels < samples) {  // interrupted: the first pass's channels so far, or the earlier pass
        if (pass == 0) stats = run;
        break;
      }
      stats = run;  // the same beamformers every pass: only the time differs
      fastest_loop = std::min(fastest_loop, run.seconds);
      if (run.seconds >= repeat_below_seconds) break;
    }
    if (stats.channels == 0) continue;  // interrupted before its first channel
    if (stats.channels == samples) stats.seconds = fastest_loop;
    stats.sum_rate /= static_cast<double>(stats.channels);
    stats.seconds /= static_cast<double>(stats.channels);
    comparison.methods[name] = stats;
  }
  return comparison;
}

}  // namespace kspin::mimo
