// kspin/mimo/kspin_solve.hpp - the K-spin beamformer, solve mode: per channel, K replicas of the
// Eq. 28 Hamiltonian (objective.hpp) start from the WMMSE solution, the MMSE beamformer and
// random beamformers, and the core engine's Adam minimizes H = -sum_k R(W^k) through the complex
// power sphere (Rescale::always: every replica keeps Tr(W W^H) = P). The replicas are uncoupled,
// so minimizing the sum improves each; the best beamformer ever seen (starts included, checked
// every `check_every` iterations and at the end) is returned, so the result is feasible and
// never worse than its WMMSE start.
#pragma once

#include "kspin/core/optimize.hpp"
#include "kspin/core/problem.hpp"
#include "kspin/mimo/objective.hpp"
#include "kspin/mimo/wmmse.hpp"

#include <cstdint>
#include <random>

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
    wmmse.validate();
  }
};

struct KSpinSolveResult {
  ComplexMatrix beamformer;
  double sum_rate = 0.0;
  double wmmse_sum_rate = 0.0;  // the WMMSE start's sum-rate
  Index best_replica = 0;       // 0: from the WMMSE start, 1: MMSE, 2..: random
  Index best_iteration = 0;     // Adam iteration where the best was seen (0: a start)
};

namespace internal {

// Tracks the best sum-rate of every replica along the Adam run (the callback of kspin_solve).
struct BestReplica {
  const ComplexMatrix* channel;
  const ComplexPowerBall<Complex>* domain;
  double noise_variance;
  Index check_every;
  Index last_iteration;
  ComplexMatrix spins;
  SumRateWorkspace work;
  KSpinSolveResult* result;

  void consider(const ComplexMatrix& parameters, Index iteration) {
    spins.resize(parameters.rows(), parameters.cols());
    domain->to_spins(parameters, spins);
    for (Index k = 0; k < spins.cols(); ++k) {
      const Eigen::Map<const ComplexMatrix> w(spins.col(k).data(), channel->rows(), channel->cols());
      const double rate = sum_rate_unchecked(*channel, w, noise_variance, work);
      if (rate > result->sum_rate) {
        result->sum_rate = rate;
        result->beamformer = w;
        result->best_replica = k;
        result->best_iteration = iteration;
      }
    }
  }
  template <class X> void on_step(const StepInfo<X>& step) {
    if (step.iteration % check_every == 0 || step.iteration == last_iteration) consider(step.x, step.iteration);
  }
};

}  // namespace internal

inline KSpinSolveResult kspin_solve(ConstMatrixRef<Complex> channel, const LinkBudget& budget,
                                    const KSpinSolveParameters& parameters = {}) {
  constexpr const char* where = "kspin_solve";
  internal::require_problem(channel, budget, where);
  parameters.validate();
  const Index antennas = channel.rows();
  const Index users = channel.cols();
  const Index replicas = 2 + parameters.random_starts;

  const ComplexMatrix mmse = mmse_beamformer(channel, budget);
  const WmmseResult start = wmmse(channel, budget, parameters.wmmse, mmse);
  ComplexMatrix x(antennas * users, replicas);
  x.col(0) = vectorized(start.beamformer);
  x.col(1) = vectorized(mmse);
  std::mt19937_64 rng(parameters.seed);
  for (Index k = 2; k < replicas; ++k) x.col(k) = vectorized(random_beamformer(antennas, users, budget.power, rng));

  KSpinSolveResult result;
  result.wmmse_sum_rate = start.sum_rate;
  result.sum_rate = -std::numeric_limits<double>::infinity();
  const ComplexMatrix channel_copy = channel;
  auto problem = make_problem(beamforming_hamiltonian(channel, budget), beamforming_domain(budget));
  internal::BestReplica best{&channel_copy, &problem.domain(), budget.noise_variance, parameters.check_every,
                             parameters.iterations, {}, {}, &result};
  best.consider(x, 0);  // the starts themselves (WMMSE's, scaled onto the sphere if inside it)
  if (parameters.iterations > 0) {
    AdamParameters adam;
    adam.learning_rate =
        parameters.learning_rate * std::sqrt(budget.power / static_cast<double>(antennas * users));
    adam.beta1 = parameters.beta1;
    adam.max_iterations = parameters.iterations;
    Adam(adam).optimize(problem, x, best);
  }
  // The sphere's rescaling can land a rounding step above P: keep the budget exact.
  fit_to_budget(result.beamformer, budget.power);
  result.sum_rate = internal::sum_rate_unchecked(channel, result.beamformer, budget.noise_variance, best.work);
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
