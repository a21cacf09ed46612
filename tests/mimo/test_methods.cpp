#include "support/helpers.hpp"

#include <kspin/mimo/methods.hpp>

#include <cstdio>
#include <filesystem>

using namespace kspin;
using namespace kspin::mimo;

namespace {
std::string methods_test_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("kspin_mimo_methods_test_" + name)).string();
}

MethodSettings quick_methods_settings() {
  MethodSettings settings;
  settings.solve.iterations = 10;
  settings.training.steps = 2;
  settings.training.training_channels = 4;
  settings.training.iterations = 2;
  return settings;
}
}  // namespace

TEST_CASE("the method registry follows the build's NLopt option", "[mimo][methods]") {
  const std::vector<std::string>& names = method_names();
  CHECK(names.front() == "mrt");
  CHECK(names.back() == "kspin_learned");
  const bool listed = std::find(names.begin(), names.end(), "slsqp") != names.end();
  CHECK(listed == has_slsqp);
  CHECK(parse_methods("kspin_solve,mrt,mrt") == std::vector<std::string>{"mrt", "kspin_solve"});
  REQUIRE_INVALID(parse_methods("mrt,foo"), "--methods", "unknown method 'foo'");
  REQUIRE_INVALID(parse_methods("mrt,,zf"), "--methods", "empty name");
  if (has_slsqp) {
    CHECK(parse_methods("slsqp") == std::vector<std::string>{"slsqp"});
  } else {
    REQUIRE_INVALID(parse_methods("slsqp"), "slsqp needs kspin built with NLopt (KSPIN_WITH_NLOPT)");
  }
}

TEST_CASE("compare_methods runs every method on the same seeded channels", "[mimo][methods]") {
  const std::vector<std::string> methods = parse_methods("mmse,wmmse,kspin_solve,kspin_learned");
  const Comparison first = compare_methods(3, 3, 10.0, 3, 5, methods, quick_methods_settings());
  const Comparison again = compare_methods(3, 3, 10.0, 3, 5, methods, quick_methods_settings());
  REQUIRE(first.methods.size() == 4);
  for (const std::string& name : methods) {
    CHECK(first.methods.at(name).sum_rate == again.methods.at(name).sum_rate);
    CHECK(first.methods.at(name).worst_power_ratio <= 1.0);
  }
  CHECK(first.methods.at("wmmse").sum_rate > first.methods.at("mmse").sum_rate);
  CHECK(first.methods.at("kspin_solve").sum_rate >= first.methods.at("wmmse").sum_rate);  // keep-best from WMMSE
  CHECK(training_seed(5) != 5);
  // The channels are random_channel's draws from Rng(seed), the same for every method: MMSE's
  // entry is the mean of its sum-rates on them, and another seed gives other channels.
  Rng rng(5);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  double mmse = 0;
  for (int c = 0; c < 3; ++c) {
    const ComplexMatrix channel = random_channel(3, 3, rng);
    mmse += sum_rate(channel, mmse_beamformer(channel, budget), budget.noise_variance) / 3.0;
  }
  CHECK(first.methods.at("mmse").sum_rate == Approx(mmse).epsilon(1e-12));
  const Comparison other = compare_methods(3, 3, 10.0, 3, 6, {"mmse"}, quick_methods_settings());
  CHECK(other.methods.at("mmse").sum_rate != first.methods.at("mmse").sum_rate);
  REQUIRE_INVALID(compare_methods(3, 3, 10.0, 0, 5, methods, quick_methods_settings()), "compare_methods", "samples");
  REQUIRE_INVALID(compare_methods(3, 3, 10.0, 1, 5, {"bogus"}, quick_methods_settings()), "unknown method 'bogus'");
}

TEST_CASE("compare_methods: a missing model file is an I/O error, a wrong-size one bad input", "[mimo][methods][errors]") {
  MethodSettings settings = quick_methods_settings();
  const std::vector<std::string> methods{"kspin_learned"};
  const std::string missing = methods_test_path("missing.txt");
  std::remove(missing.c_str());
  settings.load_model = missing;
  REQUIRE_RUNTIME_ERROR(compare_methods(3, 3, 10.0, 1, 1, methods, settings), "cannot open '" + missing + "'");
  const std::string path = methods_test_path("model_2x2.txt");
  save_learned_beamformer(LearnedBeamformer::untrained(2, 2, LinkBudget::from_snr_db(10.0), 2), path);
  settings.load_model = path;
  REQUIRE_INVALID(compare_methods(3, 3, 10.0, 1, 1, methods, settings), "is for N = 2, M = 2, not N = 3, M = 3");
  REQUIRE_INVALID(compare_methods(2, 2, 20.0, 1, 1, methods, settings), "is for P = 10");
  // The loaded model is the saved one: its entry is that model's sum-rate on Rng(1)'s channel.
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  Rng rng(1);
  const ComplexMatrix channel = random_channel(2, 2, rng);
  const LearnedBeamformer saved = LearnedBeamformer::untrained(2, 2, budget, 2);
  const double expected = sum_rate(channel, learned_beamform(saved, channel).beamformer, budget.noise_variance);
  const Comparison loaded = compare_methods(2, 2, 10.0, 1, 1, methods, settings);
  REQUIRE(loaded.methods.count("kspin_learned") == 1);
  CHECK(loaded.methods.at("kspin_learned").sum_rate == Approx(expected).epsilon(1e-12));
  // A model option that would do nothing is refused (a CLI probe's finding: it was ignored)
  REQUIRE_INVALID(compare_methods(2, 2, 10.0, 1, 1, {"mmse"}, settings), "compare_methods",
                  "load_model and save_model apply to kspin_learned, which methods leave out");
  settings.save_model = methods_test_path("model_copy.txt");
  REQUIRE_INVALID(compare_methods(2, 2, 10.0, 1, 1, methods, settings), "load_model and save_model exclude each other");
  settings.load_model.reset();
  REQUIRE_INVALID(compare_methods(2, 2, 10.0, 1, 1, {"mrt", "zf"}, settings), "apply to kspin_learned");
  std::remove(path.c_str());
}
