// kspin/rl/train/running_stats.hpp - running statistics for PPO's observation normalization and
// reward scaling (the reference implementations' RunningMeanStd / VecNormalize).
#pragma once

#include "kspin/rl/common.hpp"

#include <cmath>

namespace kspin::rl {

// Per-feature running mean and (population) variance, merged batch by batch (Chan et al.'s
// parallel update). Starts at mean 0, variance 1 with weight initial_count, as the reference
// implementations do (count = 1e-4), so early normalization is gentle.
struct RunningMeanStd {
  Vector<double> mean;
  Vector<double> variance;
  double count = 0;
};

inline RunningMeanStd make_running_mean_std(Index features, double initial_count = 1e-4) {
  detail::require(features >= 1, "make_running_mean_std", "features must be >= 1");
  detail::require(std::isfinite(initial_count) && initial_count > 0, "make_running_mean_std",
                  "initial_count must be finite and > 0");
  return {Vector<double>::Zero(features), Vector<double>::Ones(features), initial_count};
}

// Merges a batch (features x B) into the statistics.
inline void update(RunningMeanStd& stats, const InMatrix<double>& batch) {
  constexpr const char* where = "update (RunningMeanStd)";
  detail::require(batch.rows() == stats.mean.size(), where, "batch must have ", stats.mean.size(), " rows, got ",
                  batch.rows());
  detail::require(batch.cols() >= 1, where, "batch must have at least one column");
  detail::require_finite(batch, where, "batch");
  const double n = static_cast<double>(batch.cols());
  for (Index i = 0; i < batch.rows(); ++i) {
    const double batch_mean = batch.row(i).mean();
    const double batch_variance = (batch.row(i).array() - batch_mean).square().sum() / n;
    const double total = stats.count + n;
    const double delta = batch_mean - stats.mean[i];
    const double m2 = stats.variance[i] * stats.count + batch_variance * n + delta * delta * stats.count * n / total;
    stats.mean[i] += delta * n / total;
    stats.variance[i] = m2 / total;
  }
  stats.count += n;
}

// out = clip((x - mean) / sqrt(variance + epsilon), -clip, clip), column by column.
inline void normalize(const RunningMeanStd& stats, const InMatrix<double>& x, OutMatrix<double> out,
                      double clip = 10.0, double epsilon = 1e-8) {
  constexpr const char* where = "normalize (RunningMeanStd)";
  detail::require(x.rows() == stats.mean.size(), where, "x must have ", stats.mean.size(), " rows, got ", x.rows());
  detail::require(out.rows() == x.rows() && out.cols() == x.cols(), where, "out must have the shape of x");
  detail::require(std::isfinite(clip) && clip > 0, where, "clip must be finite and > 0");
  for (Index i = 0; i < x.rows(); ++i) {
    const double scale = 1.0 / std::sqrt(stats.variance[i] + epsilon);
    out.row(i) = ((x.row(i).array() - stats.mean[i]) * scale).cwiseMax(-clip).cwiseMin(clip).matrix();
  }
}

// Reward scaling (VecNormalize): keeps the discounted return G <- gamma G + r of every environment,
// tracks its variance and divides rewards by its standard deviation (no mean subtraction); G is
// reset where an episode ended.
struct RewardScaler {
  RunningMeanStd return_stats = make_running_mean_std(1);
  Vector<double> discounted_returns;
  double gamma = 0.99;
};

inline RewardScaler make_reward_scaler(Index environments, double gamma) {
  detail::require(environments >= 1, "make_reward_scaler", "environments must be >= 1");
  detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, "make_reward_scaler", "gamma must lie in (0, 1]");
  RewardScaler scaler;
  scaler.discounted_returns = Vector<double>::Zero(environments);
  scaler.gamma = gamma;
  return scaler;
}

// Scales one step of rewards (N) in place; `ended[n]` marks environments whose episode just ended.
template <class Flags>
void scale_rewards(RewardScaler& scaler, OutVector<double> rewards, const Flags& ended, double epsilon = 1e-8) {
  constexpr const char* where = "scale_rewards";
  detail::require(rewards.size() == scaler.discounted_returns.size(), where, "rewards must have ",
                  scaler.discounted_returns.size(), " entries, got ", rewards.size());
  detail::require_finite(rewards, where, "rewards");
  scaler.discounted_returns = scaler.gamma * scaler.discounted_returns + rewards;
  update(scaler.return_stats, Eigen::Map<const Matrix<double>>(scaler.discounted_returns.data(), 1, rewards.size()));
  rewards /= std::sqrt(scaler.return_stats.variance[0] + epsilon);
  for (Index n = 0; n < rewards.size(); ++n)
    if (ended[static_cast<std::size_t>(n)]) scaler.discounted_returns[n] = 0;
}

}  // namespace kspin::rl
