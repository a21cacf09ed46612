// kspin-rl: reinforcement learning with the H-term from the command line.
//
//   kspin-rl toy --problem {shortest-path,blackmailer,optimal-stopping} [--gamma G] [--json]
//       Value iteration on the App. B MDP from a sweep of initial values, without the H-term,
//       with Eq. 4-6's H-term (with_h) and with App. B's divergent H (with_paper_h); prints per
//       initial value the fraction of live states where the final policy terminates at once, and
//       with --json one final line {"problem", "gamma", "without_h": {"terminal_fraction"}, ...}
//       where terminal_fraction averages over the sweep.
// Bad arguments: a message on stderr and exit code 2.
#include <kspin/kspin.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace rl = kspin::rl;

const char* const usage =
    "usage: kspin-rl toy --problem {shortest-path,blackmailer,optimal-stopping} [--gamma G] [--json]\n"
    "  --problem P  the App. B MDP\n"
    "  --gamma G    discount in (0, 1] (default 1: Fig. 3; < 1: Fig. 4)\n"
    "  --json       print one JSON line at the end\n";

struct ToyOptions {
  std::string problem;
  double gamma = 1.0;
  bool json = false;
};

double parse_gamma(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value) || value <= 0 || value > 1)
    throw std::invalid_argument("--gamma must be a number in (0, 1], got '" + text + "'");
  return value;
}

ToyOptions parse_toy(int argc, char** argv) {
  ToyOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--json") {
      options.json = true;
    } else if (flag == "--problem" || flag == "--gamma") {
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--problem") {
        if (value != "shortest-path" && value != "blackmailer" && value != "optimal-stopping")
          throw std::invalid_argument("--problem must be shortest-path, blackmailer or optimal-stopping, got '" + value + "'");
        options.problem = value;
      } else {
        options.gamma = parse_gamma(value);
      }
    } else {
      throw std::invalid_argument("unknown option: " + flag);
    }
  }
  if (options.problem.empty()) throw std::invalid_argument("toy needs --problem");
  return options;
}

int run_toy(const ToyOptions& options) {
  const rl::FiniteMdp mdp = rl::app_b_mdp(options.problem, options.gamma);
  const std::vector<double> sweep{-5.0, -1.0, 0.0, 0.5, 0.99, 1.0, 1.1, 1.2, 2.0, 5.0, 10.0, 100.0};
  const rl::HTermMode modes[] = {rl::HTermMode::none, rl::HTermMode::segment_return, rl::HTermMode::paper_divergent};
  double totals[3] = {0, 0, 0};
  std::printf("%s, gamma = %g: fraction of live states whose final policy terminates at once\n", options.problem.c_str(),
              options.gamma);
  std::printf("%10s  %10s  %10s  %12s\n", "V0", "without_h", "with_h", "with_paper_h");
  for (double v0 : sweep) {
    double fractions[3];
    for (int m = 0; m < 3; ++m) {
      rl::ValueIterationParameters parameters;
      parameters.gamma = options.gamma;
      parameters.max_iterations = 200000;
      parameters.h_term.mode = modes[m];
      const rl::TabularResult result =
          rl::value_iteration(mdp, kspin::Vector<double>::Constant(mdp.state_count, v0), parameters);
      fractions[m] = rl::immediate_termination_fraction(mdp, result.policy);
      totals[m] += fractions[m] / static_cast<double>(sweep.size());
    }
    std::printf("%10g  %10.3f  %10.3f  %12.3f\n", v0, fractions[0], fractions[1], fractions[2]);
  }
  if (options.json) {
    std::printf("{\"problem\": \"%s\", \"gamma\": %.10g, \"initial_values\": %zu, \"without_h\": {\"terminal_fraction\": %.6f}, "
                "\"with_h\": {\"terminal_fraction\": %.6f}, \"with_paper_h\": {\"terminal_fraction\": %.6f}}\n",
                options.problem.c_str(), options.gamma, sweep.size(), totals[0], totals[1], totals[2]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
      std::cout << usage;
      return 0;
    }
    if (argc < 2) throw std::invalid_argument("missing command");
    const std::string command = argv[1];
    if (command == "toy") return run_toy(parse_toy(argc, argv));
    throw std::invalid_argument("unknown command '" + command + "' (this build has: toy)");
  } catch (const std::invalid_argument& error) {
    std::cerr << "kspin-rl: " << error.what() << '\n' << usage;
    return 2;
  }
}
