// kspin-demo: the K-spin Hamiltonian on embedded data.
//   1. The paper's Fig. 7 graph: Eq. 13 (one replica) and Eq. 16 (two replicas), checked against
//      the polynomials printed in the paper, and the ground state by enumeration.
//   2. A small replica minimization: K relaxed replicas x = tanh(theta) of a 20-vertex graph,
//      Eq. 15 minimized with Adam from several seeded starts, rounded to +-1 and compared with
//      the maximum cut found by enumerating all 2^20 partitions.
//
// Usage: kspin-demo [--seed N] [--replicas K] [--starts S] [--help]
#include <kspin/core/cli.hpp>
#include <kspin/core/core.hpp>

#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using kspin::Index;
using kspin::Matrix;
using kspin::WeightedEdge;

struct Options {
  std::uint64_t seed = 1;
  Index replicas = 4;
  int starts = 8;
};

const char* const usage =
    "usage: kspin-demo [--seed N] [--replicas K] [--starts S]\n"
    "  --seed N      seed of the random starts (default 1)\n"
    "  --replicas K  replicas of the minimization, 1..64 (default 4)\n"
    "  --starts S    random starts, 1..1000 (default 8)\n";

Options parse(int argc, char** argv) {
  Options options;
  kspin::cli::ArgumentCursor arguments(argc, argv);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    kspin::cli::exit_with_usage_on_help(flag, usage);
    if (flag == "--seed") {
      options.seed = kspin::cli::parse_seed(flag, arguments.value_of(flag));
    } else if (flag == "--replicas") {
      options.replicas = static_cast<Index>(kspin::cli::parse_integer(flag, arguments.value_of(flag), 1, 64));
    } else if (flag == "--starts") {
      options.starts = static_cast<int>(kspin::cli::parse_integer(flag, arguments.value_of(flag), 1, 1000));
    } else {
      kspin::cli::bad_argument("unknown option: " + flag);
    }
  }
  return options;
}

std::string format_spins(const Eigen::Ref<const kspin::Vector<double>>& x) {
  std::ostringstream out;
  out << '(';
  for (Index i = 0; i < x.size(); ++i) out << (i ? "," : "") << (x[i] > 0 ? "+1" : "-1");
  out << ')';
  return out.str();
}

double cut_value(const std::vector<WeightedEdge>& edges, const Eigen::Ref<const kspin::Vector<double>>& x) {
  double cut = 0;
  for (const WeightedEdge& e : edges) cut += e.weight * (1.0 - x[e.u] * x[e.v]) / 2.0;
  return cut;
}

// Maximum cut by enumerating every partition with vertex 0 fixed on one side.
double brute_force_max_cut(Index n, const std::vector<WeightedEdge>& edges, kspin::Vector<double>& best) {
  double best_cut = -1;
  kspin::Vector<double> x(n);
  for (std::uint64_t mask = 0; mask < (std::uint64_t(1) << (n - 1)); ++mask) {
    for (Index i = 0; i < n; ++i) x[i] = (i > 0 && ((mask >> (i - 1)) & 1u)) ? -1.0 : 1.0;
    const double cut = cut_value(edges, x);
    if (cut > best_cut) {
      best_cut = cut;
      best = x;
    }
  }
  return best_cut;
}

// The embedded 20-vertex graph: G(n = 20, p = 0.3) drawn from kspin::Rng with seed 2023, so that
// every platform builds the same graph.
std::vector<WeightedEdge> embedded_graph(Index n) {
  kspin::Rng rng(2023);
  std::vector<WeightedEdge> edges;
  for (Index u = 0; u < n; ++u) {
    for (Index v = u + 1; v < n; ++v) {
      if (rng.bernoulli(0.3)) edges.push_back({u, v, 1.0});
    }
  }
  return edges;
}

void fig7_section() {
  // Fig. 7 / Eq. 13: E = {(1,2), (1,4), (2,3), (2,4), (3,5), (4,5)}, written 0-based.
  const std::vector<WeightedEdge> edges{{0, 1, 1.0}, {0, 3, 1.0}, {1, 2, 1.0}, {1, 3, 1.0}, {2, 4, 1.0}, {3, 4, 1.0}};
  const auto tensor = kspin::graph_replica_tensor(5, edges);
  const auto hamiltonian = kspin::make_hamiltonian(tensor, kspin::IsingQuadratic<double>(tensor.adjacency()));

  std::cout << "== Fig. 7 graph (App. D): 5 vertices, 6 edges\n";
  const Matrix<double> ones = Matrix<double>::Ones(5, 1);
  std::cout << "Eq. 13  H(x) at x = " << format_spins(ones.col(0)) << ": " << kspin::energy(hamiltonian, ones)
            << "  (every edge uncut)\n";
  kspin::Vector<double> ground(5);
  const double max_cut = brute_force_max_cut(5, edges, ground);
  const Matrix<double> ground_matrix = ground;
  std::cout << "Eq. 13  ground state by enumeration: H = " << kspin::energy(hamiltonian, ground_matrix)
            << " at x = " << format_spins(ground) << ", cut " << max_cut << " of 6\n";

  Matrix<double> pair(5, 2);
  pair.col(0) = ground;
  pair.col(1) = ground;
  std::cout << "Eq. 16  H(x^1, x^2) with x^1 = x^2 = that ground state: " << kspin::energy(hamiltonian, pair)
            << "  (= H(x^1) + H(x^2) + x^1' W x^2)\n";
  pair.col(1) = -ground;
  std::cout << "Eq. 16  H(x^1, x^2) with x^2 = -x^1: " << kspin::energy(hamiltonian, pair)
            << "  (the cross term changes sign)\n";
  std::cout << "note: Eq. 16 as printed lacks the term x_4^1 x_1^2; the engine includes it (see the tests)\n\n";
}

int minimization_section(const Options& options) {
  const Index n = 20;
  const std::vector<WeightedEdge> edges = embedded_graph(n);
  kspin::GraphCouplingParameters coupling;
  coupling.gamma = 0.9;
  coupling.normalization = kspin::CouplingNormalization::spectral_radius;
  const auto tensor = kspin::graph_replica_tensor(n, edges, coupling);
  auto problem = kspin::make_problem(
      kspin::make_hamiltonian(tensor, kspin::IsingQuadratic<double>(tensor.adjacency())), kspin::Box<double>{});

  std::cout << "== Replica minimization of Eq. 15: " << n << " vertices, " << edges.size() << " edges, K = "
            << options.replicas << " replicas, gamma = " << coupling.gamma << ", coupling scaled by 1/rho(W) = 1/"
            << std::setprecision(4) << tensor.scale() << std::setprecision(6) << "\n";
  kspin::AdamParameters adam;
  adam.learning_rate = 0.05;
  adam.max_iterations = 300;
  const kspin::Adam optimizer(adam);
  kspin::Rng rng(options.seed);

  double best_cut = -1;
  kspin::Vector<double> best_x(n);
  std::cout << "start  final H    best replica cut\n";
  for (int start = 0; start < options.starts; ++start) {
    Matrix<double> theta(n, options.replicas);
    for (Index i = 0; i < theta.size(); ++i) theta(i) = kspin::uniform(rng, -0.1, 0.1);
    const kspin::OptimizationResult result = optimizer.optimize(problem, theta);
    problem.evaluate(theta);
    const Matrix<double> rounded = kspin::round_spins(kspin::Box<double>{}, problem.spins());
    double start_best = -1;
    for (Index k = 0; k < options.replicas; ++k) {
      const double cut = cut_value(edges, rounded.col(k));
      if (cut > start_best) start_best = cut;
      if (cut > best_cut) {
        best_cut = cut;
        best_x = rounded.col(k);
      }
    }
    std::cout << std::setw(5) << start << "  " << std::setw(9) << std::fixed << std::setprecision(3) << result.value
              << std::defaultfloat << std::setprecision(6) << "  " << start_best << '\n';
  }
  kspin::Vector<double> optimum_x(n);
  const double optimum = brute_force_max_cut(n, edges, optimum_x);
  std::cout << "best cut " << best_cut << " at x = " << format_spins(best_x) << '\n';
  std::cout << "maximum cut by enumerating 2^" << n - 1 << " partitions: " << optimum << '\n';
  std::cout << (best_cut == optimum ? "the replica minimization found the maximum cut\n"
                                    : "the replica minimization did not reach the maximum cut\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return kspin::cli::run_program("kspin-demo", usage, [&] {
    const Options options = parse(argc, argv);
    fig7_section();
    return minimization_section(options);
  });
}
