// kspin/mimo/kspin_solve.hpp - the K-spin beamformer, solve mode: per channel, K replicas of the
// Eq. 28 Hamiltonian (objective.hpp) start from the WMMSE solution, the MMSE beamformer and
// random beamformers, and the core engine's Adam minimizes H = -sum_k R(W^k) through the complex
// power sphere (Rescale::always: every replica keeps Tr(W W^H) = P). The replicas are uncoupled,
// so minimizing the sum improves each; the best beamformer ever seen (starts included, checked
// every `check_every` iterations and at the end) is returned, so the result is feasible and
// never worse than its WMMSE start. A call owns everything it uses: kspin_solve is safe to call
// from several threads at once (on different or the same channel).
#pragma once

#include "kspin/core/optimize.hpp"
#include "kspin/core/problem.hpp"
#include "kspin/mimo/common.hpp"
#include "kspin/mimo/objective.hpp"
#include "kspin/mimo/wmmse.hpp"

#include <cstdint>
#include <limits>

namespace kspin::mimo {

struct KSpinSolveParameters {
  Index random_starts = 2;        // random replicas besides the WMMSE and MMSE starts (>= 0)
  Index iterations = 300;         // Adam iterations on the K-replica Hamiltonian (>= 0)
  double learning_rate = 0.01;    // Adam step, in units of sqrt(P / (N M)) (the rms entry of W) (> 0)
  double beta1 = 0.9;             // Adam's first-moment decay, in [0, 1)
  Index check_every = 10;         // iterations between checks of every replica's sum-rate (>= 1)
  std::uint64_t seed = 1;         // seed of the random starts
  WmmseParameters wmmse;          // the WMMSE run that gives the first start

  void validate() const {
    constexpr const char* where = "KSpinSolveParameters";
    detail::require(random_starts >= 0 && random_starts <= 1000, where, "random_starts must lie in [0, 1000]");
    detail::require(iterations >= 0, where, "iterations must be >= 0");
    detail::require(std::isfinite(learning_rate) && learning_rate > 0.0, where, "learning_rate must be finite and > 0");
    detail::require(beta1 >= 0.0 && beta1 < 1.0, where, "beta1 must lie in [0, 1)");
    detail::require(check_every >= 1, where, "check_every must be >= 1");
    detail::validate_nested(wmmse, where, "wmmse");
  }
};

// status: Status::completed (the fixed `iterations` Adam steps ran: there is no convergence
// test) or Status::non_finite (the Adam run met a NaN/Inf sum-rate or gradient and stopped there;
// the result is still the best finite beamformer seen).
struct KSpinSolveResult {
  ComplexMatrix beamformer;
  double sum_rate = 0.0;
  double wmmse_sum_rate = 0.0;  // the WMMSE start's sum-rate
  Index best_replica = 0;       // 0: from the WMMSE start, 1: MMSE, 2..: random
  Index best_iteration = 0;     // Adam iteration where the best was seen (0: a start)
  Status status = Status::completed;
  Index iterations = 0;         // Adam iterations run
  // Every replica's sum-rate at its start (on the power sphere) and at Adam's last iterate,
  // without the keep-best: what the Adam phase itself did to each replica.
  Vector<double> start_sum_rates;
  Vector<double> final_sum_rates;
};

namespace detail {

// Tracks the best sum-rate of every replica along the Adam run (the callback of kspin_solve).
// Owns its copies of the channel and the domain (both small next to the run).
struct BestReplica {
  ComplexMatrix channel;
  ComplexPowerBall<Complex> domain;
  double noise_variance;
  Index check_every;
  Index last_iteration;
  ComplexMatrix spins{};
  SumRateWorkspace work{};
  ComplexMatrix best{};
  double best_rate = -std::numeric_limits<double>::infinity();
  Index best_replica = 0;
  Index best_iteration = 0;
  Vector<double> start_rates{};
  Vector<double> final_rates{};
  Vector<double> check_rates{};  // scratch of the checks between start and end (no allocation per check)

  // The sum-rate of every replica of `parameters` into `rates`; the best one kept.
  void consider(const ComplexMatrix& parameters, Index iteration, Vector<double>& rates) {
    spins.resize(parameters.rows(), parameters.cols());
    domain.to_spins(parameters, spins);
    rates.resize(spins.cols());
    for (Index k = 0; k < spins.cols(); ++k) {
      const Eigen::Map<const ComplexMatrix> w(spins.col(k).data(), channel.rows(), channel.cols());
      const double rate = sum_rate_unchecked(channel, w, noise_variance, work);
      rates[k] = rate;
      if (rate > best_rate) {
        best_rate = rate;
        best = w;
        best_replica = k;
        best_iteration = iteration;
      }
    }
  }
  template <class X> void on_step(const StepInfo<X>& step) {
    if (step.iteration == last_iteration) {
      consider(step.x, step.iteration, final_rates);
    } else if (step.iteration % check_every == 0) {
      consider(step.x, step.iteration, check_rates);
    }
  }
};

}  // namespace detail

inline KSpinSolveResult kspin_solve(ConstMatrixRef<Complex> channel, const LinkBudget& budget,
                                    const KSpinSolveParameters& parameters = {}) {
  constexpr const char* where = "kspin_solve";
  detail::require_problem(channel, budget, where);
  parameters.validate();
  const Index antennas = channel.rows();
  const Index users = channel.cols();
  const Index replicas = 2 + parameters.random_starts;

  const ComplexMatrix mmse = mmse_beamformer(channel, budget);
  const WmmseResult start = wmmse(channel, budget, parameters.wmmse, mmse);
  ComplexMatrix x(antennas * users, replicas);
  x.col(0) = vectorized(start.beamformer);
  x.col(1) = vectorized(mmse);
  Rng rng(parameters.seed);
  for (Index k = 2; k < replicas; ++k) x.col(k) = vectorized(random_beamformer(antennas, users, budget.power, rng));

  KSpinSolveResult result;
  result.wmmse_sum_rate = start.sum_rate;
  auto problem = make_problem(beamforming_hamiltonian(channel, budget), beamforming_domain(budget));
  detail::BestReplica best{channel, problem.domain(), budget.noise_variance, parameters.check_every,
                           parameters.iterations};
  best.consider(x, 0, best.start_rates);  // the starts themselves (WMMSE's, scaled onto the sphere if inside it)
  best.final_rates = best.start_rates;
  if (parameters.iterations > 0) {
    AdamParameters adam;
    adam.learning_rate =
        parameters.learning_rate * std::sqrt(budget.power / static_cast<double>(antennas * users));
    adam.beta1 = parameters.beta1;
    adam.max_iterations = parameters.iterations;
    const OptimizationResult run = Adam(adam).optimize(problem, x, best);
    result.iterations = run.iterations;
    if (run.status == Status::non_finite) result.status = Status::non_finite;
  }
  result.beamformer = std::move(best.best);
  result.best_replica = best.best_replica;
  result.best_iteration = best.best_iteration;
  result.start_sum_rates = std::move(best.start_rates);
  result.final_sum_rates = std::move(best.final_rates);
  // The sphere's rescaling can land a rounding step above P: keep the budget exact.
  fit_to_budget(result.beamformer, budget.power);
  result.sum_rate = detail::sum_rate_unchecked(channel, result.beamformer, budget.noise_variance, best.work);
  // WMMSE's own point (feasible, possibly strictly inside the ball) is a candidate too.
  if (start.sum_rate > result.sum_rate) {
    result.sum_rate = start.sum_rate;
    result.beamformer = start.beamformer;
    result.best_replica = 0;
    result.best_iteration = 0;
  }
  return result;
}

}  // namespace kspin::mimo
