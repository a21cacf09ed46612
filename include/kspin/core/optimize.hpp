// kspin/core/optimize.hpp - first-order optimizers (Adam, SGD with momentum) for the engine's
// parameters, in the style of ensmallen: optimizer.optimize(problem, x, callbacks...).
//
// A problem minimizes a real f(x) over a plain Eigen matrix or vector x (real or complex). It has
//     double evaluate_with_gradient(const X& x, X& gradient);      // preferred, or both of
//     double evaluate(const X& x);   void gradient(const X& x, X& gradient);
// and optionally
//     void project(X& x);            // called after every step (projected gradient; with
//                                    // MomentumSgd its fixed points are the constrained optima,
//                                    // with Adam in general not: prefer a parametrization there;
//                                    // kspin::projected(spin_problem) adds it to a SpinProblem)
// (Eigen::Ref parameters are fine: SpinProblem takes ConstMatrixRef / MatrixRef.)
// Complex coordinates are optimized as independent (Re, Im) pairs; the gradient must follow
// the Wirtinger convention d/dRe + i d/dIm (kspin/core/local_terms.hpp).
//
// Callbacks are optional hooks found at compile time; a callback has at least one of
//     void on_begin(const X& x);
//     bool on_step(const StepInfo<X>& step);   // or void; returning true stops the run
//     void on_end(const OptimizationResult& result, const X& x);
// Each iteration evaluates f and its gradient at x, calls on_step with that point, then steps.
// So the returned x is always the last evaluated point and result.value is f(x) there.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/callbacks.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/types.hpp"

#include <cmath>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace kspin {

// Optimizers use Status (kspin/core/status.hpp): converged (gradient norm <= gradient_tolerance),
// iteration_limit (max_iterations steps taken), stopped_by_callback (an on_step returned true),
// non_finite (f or its gradient became NaN/Inf; x is that point).
struct OptimizationResult {
  Status status = Status::iteration_limit;
  Index iterations = 0;      // steps taken (evaluations - 1)
  double value = 0;          // f at the returned x
  double gradient_norm = 0;  // Euclidean norm of the gradient at the returned x
};

template <class X> struct StepInfo {
  Index iteration;  // 0 for the starting point
  double value;
  double gradient_norm;
  const X& x;
  const X& gradient;
};

// ---------------------------------------------------------------- problem requirements
template <class P, class X>
concept HasEvaluateWithGradient = requires(P& problem, const X& x, X& g) {
  { problem.evaluate_with_gradient(x, g) } -> std::convertible_to<double>;
};
template <class P, class X>
concept HasEvaluate = requires(P& problem, const X& x) {
  { problem.evaluate(x) } -> std::convertible_to<double>;
};
template <class P, class X>
concept HasGradient = requires(P& problem, const X& x, X& g) { problem.gradient(x, g); };
template <class P, class X>
concept HasProject = requires(P& problem, X& x) { problem.project(x); };
template <class P, class X>
concept DifferentiableProblem = HasEvaluateWithGradient<P, X> || (HasEvaluate<P, X> && HasGradient<P, X>);

namespace detail {

template <class P, class X> constexpr bool check_differentiable_problem() {
  static_assert(DifferentiableProblem<P, X>,
                "kspin: an optimizer problem needs `double evaluate_with_gradient(const X& x, X& gradient)`, "
                "or both `double evaluate(const X& x)` and `void gradient(const X& x, X& gradient)`");
  return true;
}

template <class P, class X> double evaluate_problem(P& problem, const X& x, X& gradient) {
  if constexpr (HasEvaluateWithGradient<P, X>) {
    return static_cast<double>(problem.evaluate_with_gradient(x, gradient));
  } else {
    problem.gradient(x, gradient);
    return static_cast<double>(problem.evaluate(x));
  }
}

template <class C, class X> constexpr bool check_callback() {
  static_assert(hooks::HasOnBegin<C, X> || hooks::HasOnStep<C, StepInfo<X>> ||
                    hooks::HasOnEnd<C, OptimizationResult, X>,
                "kspin: a callback needs at least one of `on_begin(const X&)`, "
                "`bool on_step(const StepInfo<X>&)` (or void) and `on_end(const OptimizationResult&, const X&)`");
  return true;
}

// The coordinates of x as a real vector (complex entries as (Re, Im) pairs, which std::complex
// guarantees is their layout).
template <class X> Eigen::Map<Vector<RealOf<typename X::Scalar>>> real_view(X& x) {
  using S = typename X::Scalar;
  using Real = RealOf<S>;
  constexpr Index factor = is_complex_v<S> ? 2 : 1;
  return Eigen::Map<Vector<Real>>(reinterpret_cast<Real*>(x.data()), x.size() * factor);
}

// The loop shared by every first-order optimizer; `step(x_real, g_real, t)` moves x, t = 1, 2, ...
template <class P, class X, class Step, class... Callbacks>
OptimizationResult first_order_loop(P& problem, X& x, Index max_iterations, double gradient_tolerance,
                                    Step&& step, Callbacks&... callbacks) {
  static_assert(check_differentiable_problem<P, X>());
  static_assert((check_callback<Callbacks, X>() && ...));
  detail::require(x.size() >= 1, "optimize", "x must not be empty");
  X gradient(x.rows(), x.cols());
  (hooks::begin(callbacks, x), ...);

  OptimizationResult result;
  for (Index iteration = 0;; ++iteration) {
    gradient.setZero();
    result.value = evaluate_problem(problem, x, gradient);
    result.gradient_norm = static_cast<double>(gradient.norm());
    result.iterations = iteration;
    if (!std::isfinite(result.value) || !std::isfinite(result.gradient_norm)) {
      result.status = Status::non_finite;
      break;
    }
    [[maybe_unused]] const StepInfo<X> info{iteration, result.value, result.gradient_norm, x, gradient};
    bool stop = false;
    ((stop = hooks::step(callbacks, info) || stop), ...);
    if (stop) {
      result.status = Status::stopped_by_callback;
      break;
    }
    if (gradient_tolerance > 0 && result.gradient_norm <= gradient_tolerance) {
      result.status = Status::converged;
      break;
    }
    if (iteration == max_iterations) {
      result.status = Status::iteration_limit;
      break;
    }
    Eigen::Map<Vector<RealOf<typename X::Scalar>>> x_real = real_view(x);
    Eigen::Map<Vector<RealOf<typename X::Scalar>>> g_real = real_view(gradient);
    step(x_real, g_real, iteration + 1);
    if constexpr (HasProject<P, X>) problem.project(x);
  }
  (hooks::end(callbacks, result, x), ...);
  return result;
}

inline void require_positive_finite(double value, const char* where, const char* name) {
  require(std::isfinite(value) && value > 0, where, name, " must be finite and > 0");
}

}  // namespace detail

// ---------------------------------------------------------------- Adam
struct AdamParameters {
  double learning_rate = 1e-2;     // step size alpha (> 0)
  double beta1 = 0.9;              // decay of the first-moment average, in [0, 1)
  double beta2 = 0.999;            // decay of the second-moment average, in [0, 1)
  double epsilon = 1e-8;           // added to sqrt(v) (> 0)
  Index max_iterations = 1000;     // steps before Status::iteration_limit (>= 0)
  double gradient_tolerance = 0;   // stop with Status::converged when |grad| <= this; 0 disables

  void validate() const {
    constexpr const char* where = "AdamParameters";
    detail::require_positive_finite(learning_rate, where, "learning_rate");
    detail::require(beta1 >= 0 && beta1 < 1, where, "beta1 must lie in [0, 1)");
    detail::require(beta2 >= 0 && beta2 < 1, where, "beta2 must lie in [0, 1)");
    detail::require_positive_finite(epsilon, where, "epsilon");
    detail::require(max_iterations >= 0, where, "max_iterations must be >= 0");
    detail::require(std::isfinite(gradient_tolerance) && gradient_tolerance >= 0, where,
                    "gradient_tolerance must be finite and >= 0");
  }
};

// Kingma & Ba (2015), with bias-corrected moments.
class Adam {
 public:
  explicit Adam(AdamParameters parameters = {}) : parameters_(parameters) { parameters_.validate(); }
  const AdamParameters& parameters() const { return parameters_; }

  template <class P, class S, int R, int C, int O, int MR, int MC, class... Callbacks>
  OptimizationResult optimize(P& problem, Eigen::Matrix<S, R, C, O, MR, MC>& x, Callbacks&&... callbacks) const {
    using Real = RealOf<S>;
    const AdamParameters& p = parameters_;
    Vector<Real> first = Vector<Real>::Zero(detail::real_view(x).size());
    Vector<Real> second = first;
    auto step = [&](auto& coordinates, const auto& gradient, Index t) {
      const Real b1 = static_cast<Real>(p.beta1), b2 = static_cast<Real>(p.beta2);
      first = b1 * first + (Real(1) - b1) * gradient;
      second = b2 * second + (Real(1) - b2) * gradient.cwiseAbs2();
      const Real correction1 = Real(1) - static_cast<Real>(std::pow(p.beta1, static_cast<double>(t)));
      const Real correction2 = Real(1) - static_cast<Real>(std::pow(p.beta2, static_cast<double>(t)));
      const Real rate = static_cast<Real>(p.learning_rate);
      const Real eps = static_cast<Real>(p.epsilon);
      coordinates.array() -= rate * (first.array() / correction1) /
                             ((second.array() / correction2).sqrt() + eps);
    };
    return detail::first_order_loop(problem, x, p.max_iterations, p.gradient_tolerance, step, callbacks...);
  }

 private:
  AdamParameters parameters_;
};

// ---------------------------------------------------------------- SGD with momentum
struct SgdParameters {
  double learning_rate = 1e-2;     // step size (> 0)
  double momentum = 0.9;           // heavy-ball coefficient mu, in [0, 1)
  bool nesterov = false;           // Nesterov's look-ahead form
  Index max_iterations = 1000;     // steps before Status::iteration_limit (>= 0)
  double gradient_tolerance = 0;   // stop with Status::converged when |grad| <= this; 0 disables

  void validate() const {
    constexpr const char* where = "SgdParameters";
    detail::require_positive_finite(learning_rate, where, "learning_rate");
    detail::require(momentum >= 0 && momentum < 1, where, "momentum must lie in [0, 1)");
    detail::require(max_iterations >= 0, where, "max_iterations must be >= 0");
    detail::require(std::isfinite(gradient_tolerance) && gradient_tolerance >= 0, where,
                    "gradient_tolerance must be finite and >= 0");
  }
};

// velocity <- mu * velocity + g;  x <- x - lr * velocity  (or lr * (g + mu * velocity), Nesterov).
class MomentumSgd {
 public:
  explicit MomentumSgd(SgdParameters parameters = {}) : parameters_(parameters) { parameters_.validate(); }
  const SgdParameters& parameters() const { return parameters_; }

  template <class P, class S, int R, int C, int O, int MR, int MC, class... Callbacks>
  OptimizationResult optimize(P& problem, Eigen::Matrix<S, R, C, O, MR, MC>& x, Callbacks&&... callbacks) const {
    using Real = RealOf<S>;
    const SgdParameters& p = parameters_;
    Vector<Real> velocity = Vector<Real>::Zero(detail::real_view(x).size());
    auto step = [&](auto& coordinates, const auto& gradient, Index /*t*/) {
      const Real mu = static_cast<Real>(p.momentum);
      const Real rate = static_cast<Real>(p.learning_rate);
      velocity = mu * velocity + gradient;
      if (p.nesterov) {
        coordinates -= rate * (gradient + mu * velocity);
      } else {
        coordinates -= rate * velocity;
      }
    };
    return detail::first_order_loop(problem, x, p.max_iterations, p.gradient_tolerance, step, callbacks...);
  }

 private:
  SgdParameters parameters_;
};

// ---------------------------------------------------------------- callbacks
// Prints "iteration  value  |grad|" every `every` iterations and a final status line.
struct ProgressLine {
  std::ostream* out;
  Index every = 100;

  explicit ProgressLine(std::ostream& stream, Index every_iterations = 100) : out(&stream), every(every_iterations) {
    detail::require(every_iterations >= 1, "ProgressLine", "every must be >= 1");
  }
  template <class X> void on_step(const StepInfo<X>& step) {
    if (step.iteration % every == 0) {
      *out << "iteration " << step.iteration << "  value " << step.value << "  |grad| " << step.gradient_norm << '\n';
    }
  }
  template <class X> void on_end(const OptimizationResult& result, const X&) {
    *out << "done: " << to_string(result.status) << " after " << result.iterations << " iterations, value "
         << result.value << '\n';
  }
};

// Stops when the value has not improved by more than min_delta for `patience` iterations.
struct EarlyStopAtMinLoss {
  Index patience = 10;
  double min_delta = 0;
  double best = std::numeric_limits<double>::infinity();
  Index since_best = 0;

  explicit EarlyStopAtMinLoss(Index patience_iterations = 10, double minimum_delta = 0)
      : patience(patience_iterations), min_delta(minimum_delta) {
    detail::require(patience_iterations >= 1, "EarlyStopAtMinLoss", "patience must be >= 1");
    detail::require(std::isfinite(minimum_delta) && minimum_delta >= 0, "EarlyStopAtMinLoss",
                    "min_delta must be finite and >= 0");
  }
  template <class X> bool on_step(const StepInfo<X>& step) {
    if (step.value < best - min_delta) {
      best = step.value;
      since_best = 0;
      return false;
    }
    return ++since_best >= patience;
  }
};

// Keeps the lowest value seen and the coordinates where it was reached (X: a matrix type that
// the optimized coordinates assign to, e.g. Matrix<double> for a Vector<double> too).
template <class X = Matrix<double>> struct KeepBest {
  X best_x;
  double best_value = std::numeric_limits<double>::infinity();
  Index best_iteration = -1;

  template <class Y> void on_step(const StepInfo<Y>& step) {
    if (step.value < best_value) {
      best_value = step.value;
      best_x = step.x;
      best_iteration = step.iteration;
    }
  }
};

// Records every iteration; write_csv() prints them as "iteration,value,gradient_norm".
struct StepLog {
  struct Record {
    Index iteration;
    double value;
    double gradient_norm;
  };
  std::vector<Record> records;

  template <class X> void on_step(const StepInfo<X>& step) {
    records.push_back({step.iteration, step.value, step.gradient_norm});
  }
  void write_csv(std::ostream& out) const {
    out << "iteration,value,gradient_norm\n";
    for (const Record& r : records) out << r.iteration << ',' << r.value << ',' << r.gradient_norm << '\n';
  }
};

}  // namespace kspin
