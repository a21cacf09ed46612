// kspin/rl/train/gae.hpp - generalized advantage estimation (Schulman et al. 2016) over a rollout
// of T steps of N environments, with the time-limit distinction PPO needs: a terminated step
// does not bootstrap, a truncated one bootstraps from the value of its final observation.
//
//     delta_t = r_t + gamma (1 - terminated_t) V'_t - V(s_t)
//     A_t     = delta_t + gamma lambda (1 - done_t) A_{t+1},     done_t = terminated_t or truncated_t
//     R_t     = A_t + V(s_t)                                      (the value targets)
// V'_t is the value of the observation that followed step t: V(s_{t+1}) inside an episode, the
// final observation's value where the step was truncated (VectorEnvironment::final_observations),
// and V(s_T) of the bootstrap observation for the last step. Arrays are T x N (column = environment).
#pragma once

#include "kspin/rl/common.hpp"

#include <cmath>

namespace kspin::rl {

using BoolMatrix = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>;

struct GaeParameters {
  double gamma = 0.99;   // discount (Table 4: 0.99), in (0, 1]
  double lambda = 0.95;  // GAE parameter (Table 4: 0.95), in [0, 1]

  void validate() const {
    constexpr const char* where = "GaeParameters";
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(std::isfinite(lambda) && lambda >= 0 && lambda <= 1, where, "lambda must lie in [0, 1]");
  }
};

// WRITES advantages and returns (T x N).
inline void compute_gae(const InMatrix<double>& rewards, const InMatrix<double>& values,
                        const InMatrix<double>& next_values, const BoolMatrix& terminated, const BoolMatrix& truncated,
                        const GaeParameters& parameters, OutMatrix<double> advantages, OutMatrix<double> returns) {
  constexpr const char* where = "compute_gae";
  parameters.validate();
  const Index steps = rewards.rows(), envs = rewards.cols();
  detail::require(steps >= 1 && envs >= 1, where, "rewards must be T x N with T, N >= 1");
  auto same_shape = [&](Index rows, Index cols, const char* name) {
    detail::require(rows == steps && cols == envs, where, name, " must be ", steps, " x ", envs, " like rewards, got ",
                    rows, " x ", cols);
  };
  same_shape(values.rows(), values.cols(), "values");
  same_shape(next_values.rows(), next_values.cols(), "next_values");
  same_shape(terminated.rows(), terminated.cols(), "terminated");
  same_shape(truncated.rows(), truncated.cols(), "truncated");
  same_shape(advantages.rows(), advantages.cols(), "advantages");
  same_shape(returns.rows(), returns.cols(), "returns");
  detail::require_finite(rewards, where, "rewards");
  detail::require_finite(values, where, "values");
  detail::require_finite(next_values, where, "next_values");
  const double gamma = parameters.gamma, decay = parameters.gamma * parameters.lambda;
  for (Index n = 0; n < envs; ++n) {
    double running = 0;
    for (Index t = steps - 1; t >= 0; --t) {
      const bool ended = terminated(t, n) || truncated(t, n);
      const double bootstrap = terminated(t, n) ? 0.0 : next_values(t, n);
      const double delta = rewards(t, n) + gamma * bootstrap - values(t, n);
      running = delta + (ended ? 0.0 : decay * running);
      advantages(t, n) = running;
      returns(t, n) = running + values(t, n);
    }
  }
}

}  // namespace kspin::rl
