// kspin/mimo/slsqp.hpp - the generic-solver baseline of Table 12: sequential least-squares
// quadratic programming (NLopt's NLOPT_LD_SLSQP, Kraft 1988) on Eq. 23,
//     minimize -R(W) over (Re W, Im W) in R^{2 N M}   s.t.   |W|_F^2 - P <= 0,
// with the exact gradient of sum_rate.hpp (its Wirtinger G holds dR/dRe W and dR/dIm W), from
// the MMSE beamformer. Needs NLopt: this header includes <nlopt.h> (Debian: libnlopt-dev) and
// the program must link libnlopt (CMake: find_package(NLopt) and NLopt::nlopt), which is why
// kspin/mimo/mimo.hpp does not include it.
#pragma once

#include "kspin/mimo/baselines.hpp"
#include "kspin/mimo/common.hpp"
#include "kspin/mimo/sum_rate.hpp"

#include <nlopt.h>

#include <limits>
#include <memory>
#include <string>
#include <type_traits>

namespace kspin::mimo {

struct SlsqpParameters {
  double relative_tolerance = 1e-8;  // NLopt ftol_rel on the objective (>= 0)
  double step_tolerance = 1e-8;      // NLopt xtol_rel on W (>= 0)
  int max_evaluations = 2000;        // NLopt maxeval (>= 1)
  double max_seconds = 0.0;          // NLopt maxtime per channel; 0 means no limit (>= 0)

  void validate() const {
    constexpr const char* where = "SlsqpParameters";
    detail::require(std::isfinite(relative_tolerance) && relative_tolerance >= 0.0, where,
                    "relative_tolerance must be finite and >= 0");
    detail::require(std::isfinite(step_tolerance) && step_tolerance >= 0.0, where, "step_tolerance must be finite and >= 0");
    detail::require(max_evaluations >= 1, where, "max_evaluations must be >= 1");
    detail::require(std::isfinite(max_seconds) && max_seconds >= 0.0, where, "max_seconds must be finite and >= 0");
  }
};

// status, from NLopt's return code: Status::converged (NLOPT_SUCCESS, FTOL_REACHED, XTOL_REACHED,
// STOPVAL_REACHED), Status::iteration_limit (MAXEVAL_REACHED), Status::time_limit
// (MAXTIME_REACHED) or Status::failed (a negative code: ROUNDOFF_LIMITED, FAILURE, ...; the
// result is still the best feasible point evaluated, never worse than the MMSE start).
struct SlsqpResult {
  ComplexMatrix beamformer;
  double sum_rate = 0.0;
  int evaluations = 0;
  Status status = Status::failed;
  int nlopt_status = 0;  // NLopt's raw nlopt_result, for the details behind `status`
};

// NLopt's return code as a kspin::Status (see SlsqpResult).
inline Status status_from_nlopt(int code) {
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED: return Status::converged;
    case NLOPT_MAXEVAL_REACHED: return Status::iteration_limit;
    case NLOPT_MAXTIME_REACHED: return Status::time_limit;
    default: return Status::failed;
  }
}

namespace detail {
struct SlsqpData {
  ComplexMatrix channel;  // a copy: the callbacks get a void* to this struct only
  LinkBudget budget;
  SumRateWorkspace work;
  int evaluations = 0;
  double best_rate = -std::numeric_limits<double>::infinity();
  ComplexMatrix best;
  ComplexMatrix scaled;
};

// NLopt callbacks: C functions that must not throw (the unchecked kernels do not).
inline double slsqp_objective(unsigned n, const double* x, double* grad, void* data) {
  SlsqpData& d = *static_cast<SlsqpData*>(data);
  const Index antennas = d.channel.rows();
  const Index users = d.channel.cols();
  const Eigen::Map<const ComplexMatrix> w(reinterpret_cast<const Complex*>(x), antennas, users);
  ++d.evaluations;
  double rate = 0.0;
  if (grad != nullptr) {
    Eigen::Map<ComplexMatrix> g(reinterpret_cast<Complex*>(grad), antennas, users);
    g.setZero();
    rate = add_sum_rate_gradient_unchecked(d.channel, w, d.budget.noise_variance, -1.0, g, d.work);
  } else {
    rate = sum_rate_unchecked(d.channel, w, d.budget.noise_variance, d.work);
  }
  // SLSQP's iterates may overshoot the budget by rounding-level amounts: the candidate is the
  // point scaled back onto the ball, so the best point kept is always feasible.
  const double power = w.squaredNorm();
  if (power <= d.budget.power) {
    if (rate > d.best_rate) {
      d.best_rate = rate;
      d.best = w;
    }
  } else {
    d.scaled = w;
    fit_to_budget(d.scaled, d.budget.power);
    const double scaled_rate = sum_rate_unchecked(d.channel, d.scaled, d.budget.noise_variance, d.work);
    if (scaled_rate > d.best_rate) {
      d.best_rate = scaled_rate;
      d.best = d.scaled;
    }
  }
  (void)n;
  return -rate;
}

inline double slsqp_power_constraint(unsigned n, const double* x, double* grad, void* data) {
  const SlsqpData& d = *static_cast<const SlsqpData*>(data);
  double power = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    power += x[i] * x[i];
    if (grad != nullptr) grad[i] = 2.0 * x[i];
  }
  return power - d.budget.power;
}

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
}  // namespace detail

// SLSQP from the MMSE beamformer; returns the best feasible point NLopt evaluated (never worse
// than the start), so Tr(W W^H) <= P holds exactly.
inline SlsqpResult slsqp_beamformer(ConstMatrixRef<Complex> channel, const LinkBudget& budget,
                                    const SlsqpParameters& parameters = {}) {
  constexpr const char* where = "slsqp_beamformer";
  detail::require_problem(channel, budget, where);
  parameters.validate();
  detail::SlsqpData data{channel, budget, {}, 0, -std::numeric_limits<double>::infinity(), {}, {}};
  ComplexMatrix w = mmse_beamformer(channel, budget);
  const unsigned dimension = static_cast<unsigned>(2 * w.size());
  const std::unique_ptr<std::remove_pointer_t<nlopt_opt>, detail::NloptDeleter> opt(nlopt_create(NLOPT_LD_SLSQP, dimension));
  detail::require(opt != nullptr, where, "NLopt could not create the SLSQP optimizer");
  nlopt_set_min_objective(opt.get(), detail::slsqp_objective, &data);
  nlopt_add_inequality_constraint(opt.get(), detail::slsqp_power_constraint, &data, 1e-10 * budget.power);
  nlopt_set_ftol_rel(opt.get(), parameters.relative_tolerance);
  nlopt_set_xtol_rel(opt.get(), parameters.step_tolerance);
  nlopt_set_maxeval(opt.get(), parameters.max_evaluations);
  if (parameters.max_seconds > 0.0) nlopt_set_maxtime(opt.get(), parameters.max_seconds);
  double value = 0.0;
  const nlopt_result status = nlopt_optimize(opt.get(), reinterpret_cast<double*>(w.data()), &value);
  SlsqpResult result;
  result.nlopt_status = static_cast<int>(status);
  result.status = status_from_nlopt(result.nlopt_status);
  result.evaluations = data.evaluations;
  if (data.best.size() == 0) {  // nothing evaluated (cannot happen with maxeval >= 1): the start
    data.best = mmse_beamformer(channel, budget);
    data.best_rate = detail::sum_rate_unchecked(channel, data.best, budget.noise_variance, data.work);
  }
  result.beamformer = std::move(data.best);
  result.sum_rate = data.best_rate;
  return result;
}

}  // namespace kspin::mimo
