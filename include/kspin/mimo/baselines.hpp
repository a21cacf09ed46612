// kspin/mimo/baselines.hpp - closed-form linear beamformers, the classical baselines of Table 12:
//     MRT      w_m ~ s_m                                  (maximum-ratio transmission)
//     ZF       W ~ S (S^H S)^{-1}                         (zero-forcing, needs N >= M)
//     MMSE     W ~ S (S^H S + (M sigma^2 / P) I)^{-1}     (regularized ZF, the MMSE precoder)
//     ZF-WF    ZF directions with water-filling power over the users' effective gains
// MRT, ZF and MMSE give every user the same power P / M (each column has |w_m|^2 = P / M), so
// Tr(W W^H) = P. ZF-WF spends P across the users by water-filling. Conventions: channel.hpp.
#pragma once

#include "kspin/mimo/channel.hpp"
#include "kspin/mimo/common.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace kspin::mimo {

namespace detail {

inline void require_problem(ConstMatrixRef<Complex> channel, const LinkBudget& budget, const char* where) {
  require_channel(channel, where);
  budget.validate();
}

// Scales every nonzero column to |w_m|^2 = P / M (a zero column, from a zero channel, stays
// zero), and the total onto the budget should rounding leave it a step above P.
inline void equal_power_columns(MatrixRef<Complex> directions, double power) {
  const double per_user = power / static_cast<double>(directions.cols());
  for (Index m = 0; m < directions.cols(); ++m) {
    const double norm = directions.col(m).norm();
    if (norm > 0.0) directions.col(m) *= std::sqrt(per_user) / norm;
  }
  fit_to_budget(directions, power);
}

// S (S^H S + regularization I)^{-1}; throws when the Gram matrix is singular.
inline ComplexMatrix inverse_gram_directions(ConstMatrixRef<Complex> channel, double regularization,
                                             const char* where) {
  const Index users = channel.cols();
  ComplexMatrix gram = channel.adjoint() * channel;
  gram.diagonal().array() += regularization;
  const Eigen::LLT<ComplexMatrix> factor(gram);
  const double smallest = gram.diagonal().real().minCoeff();
  detail::require(factor.info() == Eigen::Success && smallest > 0.0, where,
                  "the channel's Gram matrix S^H S is singular (users with linearly dependent channels)");
  // A near-singular Gram matrix: reject rather than return an overflowing beamformer.
  const Vector<double> pivots = factor.matrixL().toDenseMatrix().diagonal().real();
  detail::require(pivots.minCoeff() > 1e-7 * std::sqrt(gram.diagonal().real().maxCoeff()), where,
                  "the channel's Gram matrix S^H S is numerically singular");
  ComplexMatrix directions = channel * factor.solve(ComplexMatrix::Identity(users, users));
  return directions;
}

// The ZF directions S (S^H S)^{-1} after checking the input (N >= M).
inline ComplexMatrix zero_forcing_directions(ConstMatrixRef<Complex> channel, const LinkBudget& budget,
                                             const char* where) {
  require_problem(channel, budget, where);
  detail::require(channel.rows() >= channel.cols(), where, "zero-forcing needs N >= M, got N = ", channel.rows(),
                  " antennas and M = ", channel.cols(), " users");
  return inverse_gram_directions(channel, 0.0, where);
}

}  // namespace detail

// Water-filling: p_m = max(0, level - noise_levels[m]) with sum_m p_m = power. Returns p.
inline Vector<double> water_filling(ConstVectorRef<double> noise_levels, double power) {
  constexpr const char* where = "water_filling";
  detail::require(noise_levels.size() >= 1, where, "noise_levels must not be empty");
  detail::require_finite(noise_levels, where, "noise_levels");
  detail::require(noise_levels.minCoeff() >= 0.0, where, "noise_levels must be >= 0");
  detail::require(std::isfinite(power) && power > 0.0, where, "power must be finite and > 0, got ", power);
  const Index count = noise_levels.size();
  std::vector<Index> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), Index(0));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return noise_levels[a] < noise_levels[b]; });
  // With the `active` best users on, level = (power + their noise) / active; the largest active
  // set whose worst member still lies below the level is the solution.
  double level = 0.0;
  double noise_sum = 0.0;
  for (Index active = 1; active <= count; ++active) {
    const double next = noise_levels[order[static_cast<std::size_t>(active - 1)]];
    const double candidate = (power + noise_sum + next) / static_cast<double>(active);
    if (active > 1 && candidate <= next) break;
    noise_sum += next;
    level = candidate;
  }
  Vector<double> allocation(count);
  for (Index m = 0; m < count; ++m) allocation[m] = std::max(0.0, level - noise_levels[m]);
  return allocation;
}

inline ComplexMatrix mrt_beamformer(ConstMatrixRef<Complex> channel, const LinkBudget& budget) {
  detail::require_problem(channel, budget, "mrt_beamformer");
  ComplexMatrix w = channel;
  detail::equal_power_columns(w, budget.power);
  return w;
}

inline ComplexMatrix zf_beamformer(ConstMatrixRef<Complex> channel, const LinkBudget& budget) {
  ComplexMatrix w = detail::zero_forcing_directions(channel, budget, "zf_beamformer");
  detail::equal_power_columns(w, budget.power);
  return w;
}

// Regularized ZF with the MMSE regularization M sigma^2 / P (Peel, Hochwald, Swindlehurst 2005).
inline ComplexMatrix mmse_beamformer(ConstMatrixRef<Complex> channel, const LinkBudget& budget) {
  constexpr const char* where = "mmse_beamformer";
  detail::require_problem(channel, budget, where);
  const double regularization = static_cast<double>(channel.cols()) * budget.noise_variance / budget.power;
  ComplexMatrix w = detail::inverse_gram_directions(channel, regularization, where);
  detail::equal_power_columns(w, budget.power);
  return w;
}

// ZF directions d_m / |d_m| (s_m^H d_m = 1, so user m's gain is g_m = 1 / |d_m|^2) with the
// water-filling powers over the noise levels sigma^2 / g_m.
inline ComplexMatrix zf_water_filling_beamformer(ConstMatrixRef<Complex> channel, const LinkBudget& budget) {
  ComplexMatrix w = detail::zero_forcing_directions(channel, budget, "zf_water_filling_beamformer");
  Vector<double> noise_levels(w.cols());
  for (Index m = 0; m < w.cols(); ++m) noise_levels[m] = budget.noise_variance * w.col(m).squaredNorm();
  const Vector<double> powers = water_filling(noise_levels, budget.power);
  for (Index m = 0; m < w.cols(); ++m) w.col(m) *= std::sqrt(powers[m]) / w.col(m).norm();
  fit_to_budget(w, budget.power);
  return w;
}

}  // namespace kspin::mimo
