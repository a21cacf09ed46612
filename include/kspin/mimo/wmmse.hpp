// kspin/mimo/wmmse.hpp - the weighted MMSE algorithm of Shi, Razaviyayn, Luo and He (IEEE TSP
// 2011) for the single-cell MISO downlink, all user weights 1 (the sum-rate of Eq. 23).
//
// Each iteration, from the current W (A = S^H W, T_m, I_m as in sum_rate.hpp):
//   receivers  u_m = A_mm / T_m                      (MMSE receive coefficient)
//   weights    v_m = 1 / e_m = T_m / I_m             (e_m = 1 - |A_mm|^2 / T_m, the MMSE)
//   transmit   W = (J + mu I)^{-1} B,  J = sum_m v_m |u_m|^2 s_m s_m^H,  column m of B = v_m u_m s_m
// with mu >= 0 the Lagrange multiplier of Tr(W W^H) <= P: mu = 0 when J is invertible and that
// W fits the budget, otherwise the mu with Tr(W W^H) = P, found by bisection on
//     p(mu) = sum_n phi_n / (lambda_n + mu)^2,   J = U diag(lambda) U^H,  phi_n = |(U^H B)_n.|^2,
// which decreases in mu; bisection keeps the feasible end, so every iterate satisfies the budget.
// The sum-rate never decreases from one iteration to the next (Shi et al., Theorem 3).
#pragma once

#include "kspin/mimo/baselines.hpp"
#include "kspin/mimo/common.hpp"
#include "kspin/mimo/sum_rate.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <optional>
#include <vector>

namespace kspin::mimo {

struct WmmseParameters {
  Index max_iterations = 500;        // iterations before stopping unconverged (>= 1)
  double tolerance = 1e-4;           // stop when the sum-rate rose by <= tolerance * (its value), (>= 0)
  Index bisection_iterations = 100;  // most bisection steps on mu per iteration (>= 1)
  double bisection_tolerance = 1e-12;  // stop bisecting when (mu_hi - mu_lo) <= this * mu_hi (> 0)
  bool record_history = false;       // store the sum-rate after every iteration in WmmseResult::history

  void validate() const {
    constexpr const char* where = "WmmseParameters";
    detail::require(max_iterations >= 1, where, "max_iterations must be >= 1, got ", max_iterations);
    detail::require(std::isfinite(tolerance) && tolerance >= 0.0, where, "tolerance must be finite and >= 0");
    detail::require(bisection_iterations >= 1, where, "bisection_iterations must be >= 1");
    detail::require(std::isfinite(bisection_tolerance) && bisection_tolerance > 0.0, where,
                    "bisection_tolerance must be finite and > 0");
  }
};

// status: Status::converged (an iteration raised the sum-rate by <= tolerance * its value) or
// Status::iteration_limit (max_iterations ran without that); the beamformer is the last iterate.
struct WmmseResult {
  ComplexMatrix beamformer;
  double sum_rate = 0.0;
  Index iterations = 0;
  Status status = Status::iteration_limit;
  std::vector<double> history;  // sum-rate of the start and of every iterate (record_history)
};

struct WmmseWorkspace {
  SumRateWorkspace rates;
  ComplexMatrix weighted_channel;  // S diag(v |u|^2)
  ComplexMatrix covariance;        // J, N x N
  ComplexMatrix targets;           // B, N x M
  ComplexMatrix rotated;           // U^H B
  Vector<double> phi;
  Eigen::SelfAdjointEigenSolver<ComplexMatrix> eigen;
};

namespace detail {

// One WMMSE update of `beamformer` in place.
inline void wmmse_step(ConstMatrixRef<Complex> channel, const LinkBudget& budget, const WmmseParameters& parameters,
                       ComplexMatrix& beamformer, WmmseWorkspace& work) {
  const Index antennas = channel.rows();
  const Index users = channel.cols();
  received_powers(channel, beamformer, budget.noise_variance, work.rates);
  work.weighted_channel.resize(antennas, users);
  work.targets.resize(antennas, users);
  for (Index m = 0; m < users; ++m) {
    const Complex receiver = work.rates.products(m, m) / work.rates.total[m];
    const double weight = work.rates.total[m] / work.rates.interference[m];
    work.weighted_channel.col(m) = (weight * std::norm(receiver)) * channel.col(m);
    work.targets.col(m) = (weight * receiver) * channel.col(m);
  }
  work.covariance.resize(antennas, antennas);
  work.covariance.noalias() = work.weighted_channel * channel.adjoint();
  work.eigen.compute(work.covariance);
  const Vector<double>& lambda = work.eigen.eigenvalues();  // ascending
  work.rotated.resize(antennas, users);
  work.rotated.noalias() = work.eigen.eigenvectors().adjoint() * work.targets;
  work.phi = work.rotated.rowwise().squaredNorm();
  const double largest = std::max(lambda[antennas - 1], 0.0);
  auto power_at = [&](double mu) {
    double p = 0.0;
    for (Index n = 0; n < antennas; ++n) {
      const double denominator = std::max(lambda[n], 0.0) + mu;
      p += work.phi[n] / (denominator * denominator);
    }
    return p;
  };
  double mu = 0.0;
  const bool invertible = lambda[0] > 1e-12 * largest && lambda[0] > 0.0;
  if (!invertible || power_at(0.0) > budget.power) {
    double low = 0.0;
    double high = std::sqrt(work.phi.sum() / budget.power);  // p(high) <= sum(phi) / high^2 = P
    if (high > 0.0) {
      for (Index step = 0; step < parameters.bisection_iterations; ++step) {
        const double middle = 0.5 * (low + high);
        if (power_at(middle) > budget.power) {
          low = middle;
        } else {
          high = middle;
        }
        if (high - low <= parameters.bisection_tolerance * high) break;
      }
    }
    mu = high;
  }
  for (Index n = 0; n < antennas; ++n) {
    const double denominator = std::max(lambda[n], 0.0) + mu;
    work.rotated.row(n) *= denominator > 0.0 ? 1.0 / denominator : 0.0;
  }
  beamformer.noalias() = work.eigen.eigenvectors() * work.rotated;
  fit_to_budget(beamformer, budget.power);  // rounding can leave |W|^2 a few ulps above P
}

}  // namespace detail

// WMMSE from `start` (default: the MMSE beamformer), until the relative sum-rate gain of an
// iteration is <= tolerance or max_iterations. A start outside the budget is scaled onto it.
inline WmmseResult wmmse(ConstMatrixRef<Complex> channel, const LinkBudget& budget,
                         const WmmseParameters& parameters, WmmseWorkspace& work,
                         std::optional<ComplexMatrix> start = std::nullopt) {
  constexpr const char* where = "wmmse";
  detail::require_problem(channel, budget, where);
  parameters.validate();
  WmmseResult result;
  if (start) {
    detail::require_beamformer(channel, *start, where);
    result.beamformer = std::move(*start);
    fit_to_budget(result.beamformer, budget.power);
  } else {
    result.beamformer = mmse_beamformer(channel, budget);
  }
  double rate = detail::sum_rate_unchecked(channel, result.beamformer, budget.noise_variance, work.rates);
  if (parameters.record_history) result.history.push_back(rate);
  for (Index iteration = 1; iteration <= parameters.max_iterations; ++iteration) {
    detail::wmmse_step(channel, budget, parameters, result.beamformer, work);
    const double next = detail::sum_rate_unchecked(channel, result.beamformer, budget.noise_variance, work.rates);
    if (parameters.record_history) result.history.push_back(next);
    result.iterations = iteration;
    const bool small_gain = next - rate <= parameters.tolerance * std::abs(next);
    rate = next;
    if (small_gain) {
      result.status = Status::converged;
      break;
    }
  }
  result.sum_rate = rate;
  return result;
}

inline WmmseResult wmmse(ConstMatrixRef<Complex> channel, const LinkBudget& budget,
                         const WmmseParameters& parameters = {}, std::optional<ComplexMatrix> start = std::nullopt) {
  WmmseWorkspace work;
  return wmmse(channel, budget, parameters, work, std::move(start));
}

}  // namespace kspin::mimo
