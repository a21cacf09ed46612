// kspin/rl/algo/statistics.hpp - summaries of final returns over seeds: mean, sample standard
// deviation and variance, interquartile mean, a 95% bootstrap confidence interval of the mean,
// and the variance reduction of one configuration against another (the paper's stability claim,
// Sec. 4: +H against the base algorithm on the same seeds).
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace kspin::rl {

struct SampleSummary {
  Index count = 0;
  double mean = 0;
  double std = 0;       // sample standard deviation (n - 1); 0 for one value
  double variance = 0;  // std^2
  double iqm = 0;       // interquartile mean: the mean of the middle 50% (Agarwal et al. 2021)
  double ci95_low = 0;  // percentile bootstrap of the mean
  double ci95_high = 0;
};

// The mean of what is left after dropping floor(n / 4) values from each end of the sorted
// sample (scipy.stats.trim_mean(x, 0.25)); the plain mean for n < 4.
inline double interquartile_mean(std::vector<double> values) {
  detail::require(!values.empty(), "interquartile_mean", "values must not be empty");
  std::sort(values.begin(), values.end());
  const std::size_t cut = values.size() / 4;
  double sum = 0;
  for (std::size_t i = cut; i < values.size() - cut; ++i) sum += values[i];
  return sum / static_cast<double>(values.size() - 2 * cut);
}

// Percentile bootstrap: `resamples` means of n draws with replacement; the 2.5% and 97.5%
// quantiles (linear interpolation between order statistics) of those means.
inline std::pair<double, double> bootstrap_ci95(const std::vector<double>& values, std::uint64_t seed,
                                                Index resamples = 10000) {
  constexpr const char* where = "bootstrap_ci95";
  detail::require(!values.empty(), where, "values must not be empty");
  detail::require(resamples >= 2, where, "resamples must be >= 2, got ", resamples);
  Rng rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  const std::uint64_t n = values.size();
  for (double& mean : means) {
    double sum = 0;
    for (std::uint64_t i = 0; i < n; ++i) sum += values[static_cast<std::size_t>(uniform_index(rng, n))];
    mean = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  const auto quantile = [&](double q) {
    const double position = q * static_cast<double>(means.size() - 1);
    const std::size_t below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1, means.size() - 1);
    return means[below] + (position - static_cast<double>(below)) * (means[above] - means[below]);
  };
  return {quantile(0.025), quantile(0.975)};
}

inline SampleSummary summarize(const std::vector<double>& values, std::uint64_t bootstrap_seed = 0) {
  constexpr const char* where = "summarize";
  detail::require(!values.empty(), where, "values must not be empty");
  for (const double v : values) detail::require_finite_scalar(v, where, "a value");
  SampleSummary s;
  s.count = static_cast<Index>(values.size());
  double sum = 0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  double squares = 0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.variance = values.size() > 1 ? squares / static_cast<double>(values.size() - 1) : 0.0;
  s.std = std::sqrt(s.variance);
  s.iqm = interquartile_mean(values);
  const std::pair<double, double> ci = bootstrap_ci95(values, bootstrap_seed);
  s.ci95_low = ci.first;
  s.ci95_high = ci.second;
  return s;
}

// 100 (1 - var(treated) / var(base)): positive when `treated` varies less across seeds; NaN
// when the base has no variance.
inline double variance_reduction_percent(const SampleSummary& base, const SampleSummary& treated) {
  if (!(base.variance > 0)) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (1.0 - treated.variance / base.variance);
}

}  // namespace kspin::rl
