// kspin/maxcut/replica.hpp - the paper's method (App. D, Eq. 14-15): K replicas of relaxed spins
// x = tanh(theta), minimized on the K-spin Hamiltonian sum_k H(x^k) + sum_paths J x...x with Adam
// under an entropy annealing schedule, then rounded to +-1.
#pragma once

#include "kspin/core/domains.hpp"
#include "kspin/core/entropy.hpp"
#include "kspin/core/hamiltonian.hpp"
#include "kspin/core/local_terms.hpp"
#include "kspin/core/optimize.hpp"
#include "kspin/core/problem.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/schedule.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/graph_io.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace kspin::maxcut {

struct ReplicaRelaxationParameters {
  Index replicas = 8;        // K, the replicas x^1..x^K of Eq. 15 (>= 1; K = 1 has no coupling)
  double gamma = 0.9;        // gamma of J (Eq. 15), in (0, 1]
  // How the replica coupling is scaled (see GraphCouplingParameters); spectral_radius keeps the
  // coupling of a path of k edges at the size of one replica's energy.
  CouplingNormalization normalization = CouplingNormalization::spectral_radius;
  // Independent trials per run, batched into one engine call as the disjoint union of `batch`
  // copies of the graph: W is block diagonal, so the energy is the sum of the copies' energies
  // and each copy evolves exactly as a trial of its own (>= 1).
  Index batch = 4;
  Index steps = 200;         // Adam steps per trial (>= 1)
  double learning_rate = 0.1;          // Adam step size on theta (> 0)
  double initial_spread = 0.05;        // theta starts uniform in [-spread, spread] (> 0)
  // Annealing: the energy minimized at step t is H(x) - T_t S(x), S the binary entropy of the
  // relaxed spins, with T_t falling geometrically from initial_temperature to final_temperature
  // (in units of the mean weighted degree, so one schedule fits every graph). 0 and 0 disables it.
  double initial_temperature = 1.0;    // >= 0
  double final_temperature = 0.01;     // >= 0, <= initial_temperature

  void validate() const {
    constexpr const char* where = "ReplicaRelaxationParameters";
    detail::require(replicas >= 1 && replicas <= 4096, where, "replicas must lie in [1, 4096]");
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(batch >= 1 && batch <= 65536, where, "batch must lie in [1, 65536]");
    detail::require(steps >= 1, where, "steps must be >= 1");
    detail::require(std::isfinite(learning_rate) && learning_rate > 0, where,
                    "learning_rate must be finite and > 0");
    detail::require(std::isfinite(initial_spread) && initial_spread > 0, where,
                    "initial_spread must be finite and > 0");
    detail::require(std::isfinite(initial_temperature) && initial_temperature >= 0, where,
                    "initial_temperature must be finite and >= 0");
    detail::require(std::isfinite(final_temperature) && final_temperature >= 0 &&
                        final_temperature <= initial_temperature,
                    where, "final_temperature must lie in [0, initial_temperature]");
    detail::require(!(final_temperature == 0 && initial_temperature > 0), where,
                    "final_temperature must be > 0 when initial_temperature is (the schedule is geometric)");
  }
};

namespace detail {
// sum_k H(x^k) (Eq. 12 per replica) + the replica coupling J (Eq. 15) - T S(x). The spectral
// radius of the normalization is estimated here, by power iteration on the batch's adjacency,
// asking `should_stop()` after each product: on a dense graph of millions of edges that estimate
// alone can take longer than a search's time limit, and a stop leaves the estimate so far (a lower
// bound, of the right scale). `scale` receives the estimate.
template <class ShouldStop>
auto replica_hamiltonian(const Graph& graph, const ReplicaRelaxationParameters& parameters,
                         const std::shared_ptr<double>& temperature, ShouldStop& should_stop,
                         SpectralRadiusEstimate<double>& scale) {
  detail::require(graph.vertex_count >= 1, "ReplicaRelaxation", "the graph has no vertices");
  GraphCouplingParameters coupling;
  coupling.gamma = parameters.gamma;
  coupling.normalization = graph.edges.empty() ? CouplingNormalization::none : parameters.normalization;
  // The disjoint union of `batch` copies: vertex i of copy b is b n + i.
  const Index n = graph.vertex_count;
  detail::require(n <= std::numeric_limits<int>::max() / parameters.batch, "ReplicaRelaxation",
                  "batch * vertex_count exceeds the sparse index range");
  std::vector<WeightedEdge> edges;
  edges.reserve(graph.edges.size() * static_cast<std::size_t>(parameters.batch));
  for (Index b = 0; b < parameters.batch; ++b)
    for (const WeightedEdge& e : graph.edges) edges.push_back({b * n + e.u, b * n + e.v, e.weight});
  SparseTransfer<double> adjacency(symmetric_adjacency<double>(n * parameters.batch, edges));
  std::vector<WeightedEdge>().swap(edges);  // the sparse matrix holds them now
  if (coupling.normalization == CouplingNormalization::spectral_radius) {
    // The value GraphReplicaTensor would compute, as its custom scale, with the deadline.
    scale = spectral_radius_estimate(adjacency, coupling.power_iteration, should_stop);
    if (scale.value > 0 && std::isfinite(scale.value)) {  // else the tensor refuses the graph by name
      coupling.normalization = CouplingNormalization::custom;
      coupling.custom_scale = scale.value;
    }
  }
  GraphReplicaTensor<SparseTransfer<double>> tensor(std::move(adjacency), coupling);
  IsingQuadratic<double> ising(tensor.adjacency());
  return make_hamiltonian(std::move(tensor), std::move(ising), EntropyAnnealingTerm(temperature));
}
// The same without a deadline.
inline auto replica_hamiltonian(const Graph& graph, const ReplicaRelaxationParameters& parameters,
                                const std::shared_ptr<double>& temperature) {
  bool (*never)() = [] { return false; };
  SpectralRadiusEstimate<double> scale;
  return replica_hamiltonian(graph, parameters, temperature, never, scale);
}
}  // namespace detail

// What one run of a batch of trials ended with. status is Adam's (kspin/core/status.hpp):
// iteration_limit when every one of the `steps` Adam steps ran, stopped_by_callback when
// should_stop() ended the run early (the replicas are still rounded), non_finite when the energy or
// its gradient became NaN/Inf (the replicas are rounded at that point).
struct RelaxationOutcome {
  double energy = 0;  // Eq. 15 summed over the batch at the final replicas, without the entropy term
  Status status = Status::iteration_limit;
  Index steps = 0;    // Adam steps taken
};

// One trial: theta drawn from the seed, Adam on Eq. 15 with annealing, then every replica rounded.
// The graph's adjacency, tensor and Hamiltonian are built once; trials reuse them. Not
// thread-safe and not copyable, by design: run() writes theta and the temperature that the
// Hamiltonian's entropy term reads through its shared pointer, so build one per thread (the
// solver does).
class ReplicaRelaxation {
 public:
  ReplicaRelaxation(const ReplicaRelaxation&) = delete;
  ReplicaRelaxation& operator=(const ReplicaRelaxation&) = delete;
  ReplicaRelaxation(const Graph& graph, const ReplicaRelaxationParameters& parameters)
      : ReplicaRelaxation(graph, parameters, [] { return false; }) {}
  // As above; `should_stop()` is asked during the construction's one long step, the spectral
  // radius of the normalization (see spectral_scale()), so that an anytime solver's deadline
  // holds on large graphs too.
  template <class ShouldStop>
    requires std::predicate<ShouldStop&>
  ReplicaRelaxation(const Graph& graph, const ReplicaRelaxationParameters& parameters, ShouldStop&& should_stop)
      : parameters_((parameters.validate(), parameters)), temperature_(std::make_shared<double>(0.0)),
        problem_(make_problem(detail::replica_hamiltonian(graph, parameters, temperature_, should_stop, spectral_scale_),
                              Box<double>{})) {
    double degree_sum = 0;
    for (const WeightedEdge& e : graph.edges) degree_sum += 2 * std::abs(e.weight);
    mean_degree_ = std::max(degree_sum / static_cast<double>(graph.vertex_count), 1e-300);
  }

  const ReplicaRelaxationParameters& parameters() const { return parameters_; }
  // The power iteration's estimate of rho(W) that scales the coupling (normalization
  // spectral_radius; value 0 and no iterations otherwise). status stopped_by_callback: the
  // construction's should_stop() cut it short.
  const SpectralRadiusEstimate<double>& spectral_scale() const { return spectral_scale_; }

  // Runs one batch of trials; `rounded` receives batch * K rounded replicas (trial b, replica k
  // at b K + k). The outcome holds the final energy of Eq. 15 summed over the batch (without the
  // entropy term).
  RelaxationOutcome run(std::uint64_t seed, std::vector<Spins>& rounded) {
    return run(seed, rounded, [] { return false; });
  }

  // As above, but `should_stop()` is asked at every point Adam evaluates; when it says true the
  // relaxation ends there and the current replicas are rounded (an anytime solver's deadline;
  // the outcome's status is then stopped_by_callback).
  template <class ShouldStop>
    requires std::predicate<ShouldStop&>
  RelaxationOutcome run(std::uint64_t seed, std::vector<Spins>& rounded, ShouldStop&& should_stop) {
    const Index rows = problem_.hamiltonian().size();
    const Index n = rows / parameters_.batch;
    const Index k_count = parameters_.replicas;
    Rng rng(seed);
    theta_.resize(rows, k_count);
    for (Index k = 0; k < k_count; ++k)
      for (Index i = 0; i < rows; ++i) theta_(i, k) = parameters_.initial_spread * (2 * rng.uniform01() - 1);
    const double t0 = parameters_.initial_temperature * mean_degree_;
    const double t1 = parameters_.final_temperature * mean_degree_;
    const Index steps = parameters_.steps;
    TemperatureSchedule schedule{temperature_.get(), GeometricSchedule{t0, t1, steps}};
    *temperature_ = t0;
    AdamParameters adam;
    adam.learning_rate = parameters_.learning_rate;
    adam.max_iterations = steps;
    StopWhen<std::remove_reference_t<ShouldStop>> deadline{&should_stop};
    const OptimizationResult adam_result = Adam(adam).optimize(problem_, theta_, schedule, deadline);
    *temperature_ = 0;
    RelaxationOutcome outcome;
    outcome.energy = problem_.evaluate(theta_);
    outcome.status = adam_result.status;
    outcome.steps = adam_result.iterations;
    rounded.resize(static_cast<std::size_t>(parameters_.batch * k_count));
    for (Index b = 0; b < parameters_.batch; ++b)
      for (Index k = 0; k < k_count; ++k) {
        Spins& spins = rounded[b * k_count + k];
        spins.resize(static_cast<std::size_t>(n));
        for (Index i = 0; i < n; ++i) spins[i] = theta_(b * n + i, k) >= 0 ? 1 : -1;
      }
    return outcome;
  }

  // theta of the last run's final point (batch n x K; the relaxed spins are x = tanh(theta),
  // vertex i of trial b in row b n + i, replica k in column k); empty before the first run.
  const Matrix<double>& theta() const { return theta_; }

 private:
  template <class Predicate> struct StopWhen {
    Predicate* predicate;
    template <class X> bool on_step(const StepInfo<X>&) { return (*predicate)(); }
  };

  using NeverStop = bool (*)();
  using Problem = decltype(make_problem(detail::replica_hamiltonian(std::declval<const Graph&>(),
                                                                    std::declval<const ReplicaRelaxationParameters&>(),
                                                                    std::declval<const std::shared_ptr<double>&>(),
                                                                    std::declval<NeverStop&>(),
                                                                    std::declval<SpectralRadiusEstimate<double>&>()),
                                        Box<double>{}));

  // Declared before problem_, whose construction fills it.
  SpectralRadiusEstimate<double> spectral_scale_{0, 0, Status::converged};
  ReplicaRelaxationParameters parameters_;
  std::shared_ptr<double> temperature_;
  Problem problem_;
  Matrix<double> theta_;
  double mean_degree_ = 1;
};

}  // namespace kspin::maxcut
