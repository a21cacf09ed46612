// kspin/mimo/learned.hpp - the K-spin beamformer, learned mode (App. F.2): a small parametric
// update W^{k+1} = f_theta(S, W^k) unrolled K steps from the MMSE beamformer W^0,
// trained once over sampled channels to maximize Eq. 28, sum_{k=1..K} R(W^k) (evaluated through
// the engine, objective.hpp), then applied to new channels in K cheap steps.
//
// The update works in user space, W = S X (X in C^{M x M}; a part of W outside the span of the
// channels only wastes power), with the Gram matrix G = S^H S, so that A = S^H W = G X. Step k:
//   receivers and weights from A^k = G X^k as in WMMSE:  u_m = A_mm / T_m,  v_m = T_m / I_m
//   regularized transmit update (Christensen et al. 2008, with a learned regularization):
//       (D G + mu_k I) X~ = diag(v u),   D = diag(v_m |u_m|^2),
//       mu_k = exp(theta_mu[k]) * sigma^2 sum_m v_m |u_m|^2 / P
//     which is S^H-times the N-space step (S D S^H + mu I) W~ = S diag(v u) of WMMSE; with
//     theta_mu = 0 it is the closed-form mu of Christensen et al.;
//   learned over-relaxation  Y = X~ + theta_x[k] (X~ - X^k),  then  X^{k+1} = Y sqrt(P / |S Y|^2)
//     (|S Y|_F^2 = Re tr(Y^H G Y)), the power sphere Tr(W W^H) = P.
// Each step costs an M x M Cholesky factorization and its inverse (G X~ follows from the inverse
// without a product): no eigendecomposition and no bisection, which is what makes it cheaper
// than a WMMSE iteration.
// theta = (theta_mu, theta_x), 2K numbers.
// Training: the core engine's Adam on theta with central-difference gradients of the mean of
// -Eq. 28 over a fixed, seeded set of training channels (theta is small; the gradient with
// respect to W inside each step is analytic, the one with respect to theta is numerical). The
// curriculum option first trains on the convex-in-spirit MMSE surrogate sum_k sum_m MSE_m(W^k).
// The best iterate W^0..W^K (by sum-rate) is returned, so the result never falls below MMSE.
// Threads: a LearnedBeamformer is plain data (share it freely); a LearnedWorkspace and a
// LearnedObjective hold scratch and must not be used by two threads at once (one per thread).
#pragma once

#include "kspin/core/interrupt.hpp"
#include "kspin/core/finite_difference.hpp"
#include "kspin/core/optimize.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/mimo/baselines.hpp"
#include "kspin/mimo/common.hpp"
#include "kspin/mimo/objective.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace kspin::mimo {

// The trained parameters and the system they were trained for (plain data).
struct LearnedBeamformer {
  Index antennas = 0;
  Index users = 0;
  LinkBudget budget;
  Vector<double> log_mu_scale;   // theta_mu, one per step (K entries)
  Vector<double> extrapolation;  // theta_x, one per step (K entries)

  Index steps() const { return log_mu_scale.size(); }

  // K steps with the untrained defaults theta = 0 (Christensen et al.'s closed-form mu, no extrapolation).
  static LearnedBeamformer untrained(Index antennas, Index users, const LinkBudget& budget, Index steps) {
    LearnedBeamformer model{antennas, users, budget, Vector<double>::Zero(steps), Vector<double>::Zero(steps)};
    model.validate();
    return model;
  }

  void validate() const {
    constexpr const char* where = "LearnedBeamformer";
    detail::require(antennas >= 1, where, "antennas must be >= 1, got ", antennas);
    detail::require(users >= 1, where, "users must be >= 1, got ", users);
    detail::validate_nested(budget, where, "budget");
    detail::require(log_mu_scale.size() >= 1 && log_mu_scale.size() <= 1000, where,
                    "steps (K) must lie in [1, 1000], got ", log_mu_scale.size());
    detail::require(extrapolation.size() == log_mu_scale.size(), where, "extrapolation must have K = ",
                    log_mu_scale.size(), " entries like log_mu_scale, got ", extrapolation.size());
    detail::require_finite(log_mu_scale, where, "log_mu_scale");
    detail::require_finite(extrapolation, where, "extrapolation");
    detail::require(log_mu_scale.cwiseAbs().maxCoeff() <= 30.0, where, "log_mu_scale entries must lie in [-30, 30]");
    detail::require(extrapolation.cwiseAbs().maxCoeff() <= 10.0, where, "extrapolation entries must lie in [-10, 10]");
  }
};

struct LearnedWorkspace {
  ComplexMatrix gram;        // G = S^H S
  ComplexMatrix current;     // X^k
  ComplexMatrix update;      // X~, then Y
  ComplexMatrix system;      // D^{1/2} G D^{1/2} + mu I, then G X~
  ComplexMatrix targets;     // diag(v u)
  ComplexMatrix best;        // the best X so far
  Vector<double> gains;      // d_m = v_m |u_m|^2
  Vector<double> roots;      // sqrt(d_m)
  SumRateWorkspace rates;    // products = A = G X
  Eigen::LLT<ComplexMatrix> llt;
  bool record_trace = false;          // when set, every run fills `trace`
  std::vector<ComplexMatrix> trace;   // X^0..X^K of the last run (record_trace; training)
};

// status: Status::completed (the K steps ran) or Status::non_finite (an iterate's sum-rate was
// NaN/Inf, which a degenerate channel can cause; the best finite iterate is returned).
struct LearnedResult {
  ComplexMatrix beamformer;
  double sum_rate = 0.0;        // of the best iterate W^0..W^K (the returned beamformer)
  Index best_step = 0;          // 0: the MMSE start
  double final_sum_rate = 0.0;  // of the last iterate W^K itself (no keep-best)
  Status status = Status::completed;
};

namespace detail {

// |S X|_F^2 = Re tr(X^H G X), with G X already in `gx`.
inline double user_space_power(const ComplexMatrix& x, const ComplexMatrix& gx) {
  return (x.conjugate().cwiseProduct(gx)).sum().real();
}

// X^0: the MMSE beamformer in user space, (G + M sigma^2/P I)^{-1} with |w_m|^2 = P / M.
inline void user_space_mmse(const LinkBudget& budget, LearnedWorkspace& work) {
  const Index users = work.gram.rows();
  work.system = work.gram;
  work.system.diagonal().array() += static_cast<double>(users) * budget.noise_variance / budget.power;
  work.llt.compute(work.system);
  work.current.setIdentity(users, users);
  work.llt.solveInPlace(work.current);
  work.rates.products.noalias() = work.gram * work.current;
  const double per_user = budget.power / static_cast<double>(users);
  for (Index m = 0; m < users; ++m) {
    const double norm2 = work.current.col(m).dot(work.rates.products.col(m)).real();
    const double scale = norm2 > 0.0 ? std::sqrt(per_user / norm2) : 0.0;
    work.current.col(m) *= scale;
    work.rates.products.col(m) *= scale;
  }
}

// What run_learned reports besides work.best.
struct LearnedRun {
  double best_rate = 0.0;
  Index best_step = 0;
  double final_rate = 0.0;  // of X^K
  bool finite = true;       // every iterate's sum-rate was finite
};

// Runs the K steps from work.gram; the best X in work.best.
inline LearnedRun run_learned(const LearnedBeamformer& model, LearnedWorkspace& work) {
  const LinkBudget& budget = model.budget;
  const Index users = work.gram.rows();
  user_space_mmse(budget, work);
  powers_from_products(budget.noise_variance, work.rates);
  LearnedRun run;
  run.best_rate = rate_from_powers(work.rates);
  run.final_rate = run.best_rate;
  run.finite = std::isfinite(run.best_rate);
  work.best = work.current;
  work.trace.clear();
  if (work.record_trace) work.trace.push_back(work.current);
  work.targets.setZero(users, users);
  work.gains.resize(users);
  for (Index k = 0; k < model.steps(); ++k) {
    double gain_sum = 0.0;
    for (Index m = 0; m < users; ++m) {
      const Complex receiver = work.rates.products(m, m) / work.rates.total[m];
      const double weight = work.rates.total[m] / work.rates.interference[m];
      work.gains[m] = weight * std::norm(receiver);
      work.targets(m, m) = weight * receiver;
      gain_sum += work.gains[m];
    }
    const double mu = std::exp(model.log_mu_scale[k]) * budget.noise_variance * gain_sum / budget.power;
    // (D G + mu I) X~ = diag(v u) in the Hermitian form X~ = D^{1/2} (D^{1/2} G D^{1/2} + mu I)^{-1}
    // D^{-1/2} diag(v u): one Cholesky factorization. Column i of D^{-1/2} diag(v u) is
    // e_i sqrt(v_i) u_i / |u_i|; a user with u_i = 0 has a zero column (its target is 0).
    work.roots = work.gains.cwiseSqrt();
    work.system.noalias() = work.roots.asDiagonal() * work.gram * work.roots.asDiagonal();
    work.system.diagonal().array() += mu;
    work.llt.compute(work.system);  // the factorization keeps its own copy: work.system is free again
    work.update.setIdentity(users, users);
    work.llt.solveInPlace(work.update);  // M^{-1}, M = D^{1/2} G D^{1/2} + mu I
    // With every d_m well above 0, D^{1/2} G D^{1/2} M^{-1} = I - mu M^{-1} gives
    //     G X~ = D^{-1/2} (I - mu M^{-1}) D^{-1/2} diag(v u)
    // without a product with G; otherwise G X~ is formed explicitly below.
    const bool direct = work.roots.minCoeff() > 1e-6 * work.roots.maxCoeff();
    for (Index i = 0; i < users; ++i) {
      const Complex c = work.roots[i] > 0.0 ? work.targets(i, i) / work.roots[i] : Complex(0.0);
      for (Index m = 0; m < users; ++m) {
        const Complex inverse = work.update(m, i);
        if (direct) work.system(m, i) = ((m == i ? 1.0 : 0.0) - mu * inverse) * c / work.roots[m];
        work.update(m, i) = work.roots[m] * inverse * c;
      }
    }
    const double beta = model.extrapolation[k];
    if (beta != 0.0) work.update += beta * (work.update - work.current);
    if (direct) {
      // G Y = (1 + beta) G X~ - beta G X^k, and G X^k is the current A.
      if (beta != 0.0) work.system = (1.0 + beta) * work.system - beta * work.rates.products;
      work.rates.products.swap(work.system);
    } else {
      work.rates.products.noalias() = work.gram * work.update;
    }
    const double power = user_space_power(work.update, work.rates.products);
    const double scale = power > 0.0 ? std::sqrt(budget.power / power) : 0.0;
    work.current = scale * work.update;
    work.rates.products *= scale;
    powers_from_products(budget.noise_variance, work.rates);
    const double rate = rate_from_powers(work.rates);
    if (work.record_trace) work.trace.push_back(work.current);
    run.final_rate = rate;
    if (!std::isfinite(rate)) run.finite = false;
    if (rate > run.best_rate || !std::isfinite(run.best_rate)) {
      if (std::isfinite(rate)) {
        run.best_rate = rate;
        work.best = work.current;
        run.best_step = k + 1;
      }
    }
  }
  return run;
}

inline void require_model_channel(const LearnedBeamformer& model, ConstMatrixRef<Complex> channel, const char* where) {
  require_channel(channel, where);
  detail::require(channel.rows() == model.antennas && channel.cols() == model.users, where,
                  "the channel is ", channel.rows(), " x ", channel.cols(), " but the model was trained for N = ",
                  model.antennas, " antennas and M = ", model.users, " users");
}

}  // namespace detail

// Applies the trained update to one channel: K cheap steps from MMSE, the best iterate returned.
inline LearnedResult learned_beamform(const LearnedBeamformer& model, ConstMatrixRef<Complex> channel,
                                      LearnedWorkspace& work) {
  constexpr const char* where = "learned_beamform";
  model.validate();
  detail::require_model_channel(model, channel, where);
  work.gram.resize(channel.cols(), channel.cols());
  work.gram.noalias() = channel.adjoint() * channel;
  const detail::LearnedRun run = detail::run_learned(model, work);
  LearnedResult result;
  result.sum_rate = run.best_rate;
  result.best_step = run.best_step;
  result.final_sum_rate = run.final_rate;
  result.status = run.finite ? Status::completed : Status::non_finite;
  result.beamformer.noalias() = channel * work.best;
  fit_to_budget(result.beamformer, model.budget.power);  // rounding can leave |W|^2 ulps above P
  return result;
}

inline LearnedResult learned_beamform(const LearnedBeamformer& model, ConstMatrixRef<Complex> channel) {
  LearnedWorkspace work;
  return learned_beamform(model, channel, work);
}

// ---------------------------------------------------------------- training
struct LearnedTrainingParameters {
  Index steps = 6;                  // K, the unrolled steps (>= 1)
  Index training_channels = 128;    // channels sampled once for training (>= 1)
  Index iterations = 60;            // Adam iterations on theta for the sum-rate objective (>= 0)
  Index warmup_iterations = 0;      // curriculum: Adam iterations on the MMSE surrogate first (>= 0)
  double learning_rate = 0.05;      // Adam step on theta (> 0)
  double finite_difference_step = 1e-4;  // central-difference step on theta (> 0)
  std::uint64_t seed = 1;           // seed of the training channels (kspin::Rng, random_channel)

  void validate() const {
    constexpr const char* where = "LearnedTrainingParameters";
    detail::require(steps >= 1 && steps <= 1000, where, "steps must lie in [1, 1000], got ", steps);
    detail::require(training_channels >= 1, where, "training_channels must be >= 1");
    detail::require(iterations >= 0, where, "iterations must be >= 0");
    detail::require(warmup_iterations >= 0, where, "warmup_iterations must be >= 0");
    detail::require(std::isfinite(learning_rate) && learning_rate > 0.0, where, "learning_rate must be finite and > 0");
    detail::require(std::isfinite(finite_difference_step) && finite_difference_step > 0.0, where,
                    "finite_difference_step must be finite and > 0");
  }
};

// status: Status::completed (the fixed warm-up and Adam iterations ran; there is no convergence
// test) or Status::non_finite (an Adam run met a NaN/Inf objective or gradient and stopped there).
struct LearnedTrainingReport {
  double initial_objective = 0.0;  // mean Eq. 28 over the training channels with theta = 0
  double final_objective = 0.0;    // the same with the trained theta
  Status status = Status::completed;
};

// The training objective: the mean over channels of Eq. 28 (sum over iterates 1..K of the
// sum-rate) through the engine, or of sum_k sum_m MSE_m (the curriculum's surrogate). Owns its
// channels (a copy, or moved in). mean_objective() writes its scratch (and each channel's
// Hamiltonian, whose local term has scratch too), so one instance must not be used by two threads
// at once; copies are independent.
class LearnedObjective {
 public:
  LearnedObjective(std::vector<ComplexMatrix> channels, Index antennas, Index users, const LinkBudget& budget,
                   Index steps)
      : channels_(std::move(channels)), antennas_(antennas), users_(users), budget_(budget), steps_(steps) {
    detail::require(!channels_.empty(), "LearnedObjective", "channels must not be empty");
    detail::require(steps >= 1 && steps <= 1000, "LearnedObjective", "steps must lie in [1, 1000], got ", steps);
    budget.validate();
    hamiltonians_.reserve(channels_.size());
    grams_.reserve(channels_.size());
    for (const ComplexMatrix& channel : channels_) {
      detail::require(channel.rows() == antennas && channel.cols() == users, "LearnedObjective",
                      "every training channel must be N x M = ", antennas, " x ", users);
      hamiltonians_.push_back(beamforming_hamiltonian(channel, budget));
      grams_.push_back(channel.adjoint() * channel);
    }
    work_.record_trace = true;
  }

  const std::vector<ComplexMatrix>& channels() const { return channels_; }

  // The model that theta (log_mu_scale then extrapolation, 2K entries) stands for.
  LearnedBeamformer model(ConstVectorRef<double> theta) const {
    return LearnedBeamformer{antennas_, users_, budget_, theta.head(steps_), theta.tail(steps_)};
  }

  // Mean Eq. 28 (use_mse = false) or mean sum of MSEs (true) of the K iterates W^1..W^K.
  double mean_objective(ConstVectorRef<double> theta, bool use_mse) {
    const LearnedBeamformer current = model(theta);
    double total = 0.0;
    iterates_.resize(antennas_ * users_, steps_);
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      const ComplexMatrix& channel = channels_[c];
      work_.gram = grams_[c];
      detail::run_learned(current, work_);
      for (Index k = 1; k <= steps_; ++k) {
        Eigen::Map<ComplexMatrix> w(iterates_.col(k - 1).data(), antennas_, users_);
        w.noalias() = channel * work_.trace[static_cast<std::size_t>(k)];
        if (use_mse) total += sum_mse(channel, w, budget_.noise_variance, mse_work_);
      }
      if (!use_mse) total += k_iterate_sum_rate(hamiltonians_[c], iterates_, chain_work_);
    }
    return total / static_cast<double>(channels_.size());
  }

 private:
  std::vector<ComplexMatrix> channels_;
  Index antennas_;
  Index users_;
  LinkBudget budget_;
  Index steps_;
  std::vector<BeamformingHamiltonian> hamiltonians_;
  std::vector<ComplexMatrix> grams_;
  LearnedWorkspace work_;
  ComplexMatrix iterates_;
  ChainWorkspace<Complex> chain_work_;
  SumRateWorkspace mse_work_;
};

namespace detail {
// theta -> the quantity to minimize (-Eq. 28 or the MSE sum), with a central-difference gradient.
struct LearnedTrainingProblem {
  LearnedObjective* objective;
  bool use_mse;
  double step;

  double value(const Vector<double>& theta) {
    const double mean = objective->mean_objective(theta, use_mse);
    return use_mse ? mean : -mean;
  }
  double evaluate(const Vector<double>& theta) { return value(theta); }
  void gradient(const Vector<double>& theta, Vector<double>& out) {
    out = central_difference_gradient([&](const Vector<double>& t) { return value(t); }, theta, step);
  }
};
}  // namespace detail

namespace detail {
// Adam's callback that ends the training at the next iteration after an interrupt (Ctrl-C once a
// program installed kspin/core/interrupt.hpp's handler).
struct StopOnInterrupt {
  template <class X> bool on_step(const StepInfo<X>&) const { return interrupt_requested(); }
};
}  // namespace detail

// Trains theta for N x M channels at `budget` over `training_channels` seeded CN(0, 1) channels.
// An interrupt ends it at the next Adam iteration with the best theta so far (report->status
// interrupted).
inline LearnedBeamformer train_learned_beamformer(Index antennas, Index users, const LinkBudget& budget,
                                                  const LearnedTrainingParameters& parameters,
                                                  LearnedTrainingReport* report = nullptr) {
  constexpr const char* where = "train_learned_beamformer";
  detail::require(antennas >= 1 && users >= 1, where, "antennas and users must be >= 1");
  budget.validate();
  parameters.validate();
  Rng rng(parameters.seed);
  std::vector<ComplexMatrix> channels;
  channels.reserve(static_cast<std::size_t>(parameters.training_channels));
  for (Index c = 0; c < parameters.training_channels; ++c) channels.push_back(random_channel(antennas, users, rng));
  LearnedObjective objective(std::move(channels), antennas, users, budget, parameters.steps);
  Vector<double> theta = Vector<double>::Zero(2 * parameters.steps);
  Status status = Status::completed;
  if (report != nullptr) report->initial_objective = objective.mean_objective(theta, false);
  AdamParameters adam;
  adam.learning_rate = parameters.learning_rate;
  if (parameters.warmup_iterations > 0) {
    detail::LearnedTrainingProblem warmup{&objective, true, parameters.finite_difference_step};
    adam.max_iterations = parameters.warmup_iterations;
    const Status ended = Adam(adam).optimize(warmup, theta, detail::StopOnInterrupt{}).status;
    if (ended == Status::non_finite) status = Status::non_finite;
  }
  if (parameters.iterations > 0 && !interrupt_requested()) {
    detail::LearnedTrainingProblem problem{&objective, false, parameters.finite_difference_step};
    adam.max_iterations = parameters.iterations;
    KeepBest<Vector<double>> best;
    const Status ended = Adam(adam).optimize(problem, theta, best, detail::StopOnInterrupt{}).status;
    if (ended == Status::non_finite) status = Status::non_finite;
    if (best.best_iteration >= 0) theta = best.best_x;  // the best theta seen on the training objective
  }
  // Keep theta inside the ranges validate() accepts.
  for (Index i = 0; i < parameters.steps; ++i) theta[i] = std::clamp(theta[i], -30.0, 30.0);
  for (Index i = parameters.steps; i < theta.size(); ++i) theta[i] = std::clamp(theta[i], -10.0, 10.0);
  if (status == Status::completed && interrupt_requested()) status = Status::interrupted;
  if (report != nullptr) {
    report->final_objective = objective.mean_objective(theta, false);
    report->status = status;
  }
  LearnedBeamformer model = objective.model(theta);
  model.validate();
  return model;
}

// ---------------------------------------------------------------- save / load
// A versioned text file:
//     kspin-mimo-learned 1
//     antennas N
//     users M
//     power P
//     noise_variance sigma2
//     steps K
//     log_mu_scale t_0 .. t_{K-1}
//     extrapolation t_0 .. t_{K-1}
// Numbers are written with 17 significant digits, so a load returns the saved model exactly.
// Errors: a file that cannot be opened, read or written raises std::runtime_error (fail_io); a
// malformed file or one outside validate()'s ranges is bad input, std::invalid_argument naming
// the file and the line.
inline constexpr int learned_file_version = 1;

inline void save_learned_beamformer(const LearnedBeamformer& model, const std::string& path) {
  model.validate();
  std::ostringstream out;  // written whole and replaced atomically (write_text_file)
  out << std::setprecision(17);
  out << "kspin-mimo-learned " << learned_file_version << '\n';
  out << "antennas " << model.antennas << '\n' << "users " << model.users << '\n';
  out << "power " << model.budget.power << '\n' << "noise_variance " << model.budget.noise_variance << '\n';
  out << "steps " << model.steps() << '\n';
  out << "log_mu_scale";
  for (Index k = 0; k < model.steps(); ++k) out << ' ' << model.log_mu_scale[k];
  out << "\nextrapolation";
  for (Index k = 0; k < model.steps(); ++k) out << ' ' << model.extrapolation[k];
  out << '\n';
  detail::write_text_file(path, out.str(), "save_learned_beamformer: cannot open the file for writing");
}

namespace detail {
// The whole of `text` as a finite number, or nothing.
inline std::optional<double> parse_finite_number(const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// Reads "key v1 .. vn" from line `line` of `path`; errors name the file and the line.
class LearnedFileReader {
 public:
  explicit LearnedFileReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) detail::fail_io("load_learned_beamformer", "cannot open '", path, "'");
  }
  [[noreturn]] void fail(const std::string& what) const {
    detail::fail("load_learned_beamformer", path_, ":", line_, ": ", what);
  }
  std::vector<std::string> fields(const std::string& key, std::size_t count) {
    std::string text;
    ++line_;
    if (!std::getline(in_, text)) {
      if (in_.bad()) detail::fail_io("load_learned_beamformer", "reading '", path_, "' failed");
      fail("expected '" + key + "', found the end of the file");
    }
    std::istringstream words(text);
    std::vector<std::string> parts;
    for (std::string word; words >> word;) parts.push_back(word);
    if (parts.empty() || parts[0] != key) fail("expected '" + key + "'");
    if (parts.size() != count + 1) {
      fail("'" + key + "' needs " + std::to_string(count) + " value(s), got " + std::to_string(parts.size() - 1));
    }
    parts.erase(parts.begin());
    return parts;
  }
  double number(const std::string& key, const std::string& text) const {
    const std::optional<double> value = parse_finite_number(text);
    if (!value) fail("'" + key + "' has a bad number '" + text + "'");
    return *value;
  }
  Index integer(const std::string& key, const std::string& text, Index low, Index high) const {
    const double value = number(key, text);
    if (value != std::floor(value) || value < static_cast<double>(low) || value > static_cast<double>(high)) {
      fail("'" + key + "' must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " + text);
    }
    return static_cast<Index>(value);
  }
  void expect_end() {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      if (text.find_first_not_of(" \t\r") != std::string::npos) fail("unexpected content after the model");
    }
    if (in_.bad()) detail::fail_io("load_learned_beamformer", "reading '", path_, "' failed");
  }

 private:
  std::string path_;
  std::ifstream in_;
  Index line_ = 0;
};
}  // namespace detail

inline LearnedBeamformer load_learned_beamformer(const std::string& path) {
  detail::LearnedFileReader reader(path);
  const std::vector<std::string> header = reader.fields("kspin-mimo-learned", 1);
  if (header[0] != std::to_string(learned_file_version)) {
    reader.fail("unsupported version '" + header[0] + "' (this kspin reads version " +
                std::to_string(learned_file_version) + ")");
  }
  LearnedBeamformer model;
  model.antennas = reader.integer("antennas", reader.fields("antennas", 1)[0], 1, 1 << 20);
  model.users = reader.integer("users", reader.fields("users", 1)[0], 1, 1 << 20);
  model.budget.power = reader.number("power", reader.fields("power", 1)[0]);
  if (model.budget.power <= 0.0) reader.fail("'power' must be > 0");
  model.budget.noise_variance = reader.number("noise_variance", reader.fields("noise_variance", 1)[0]);
  if (model.budget.noise_variance <= 0.0) reader.fail("'noise_variance' must be > 0");
  const Index steps = reader.integer("steps", reader.fields("steps", 1)[0], 1, 1000);
  const std::size_t count = static_cast<std::size_t>(steps);
  const std::vector<std::string> mu = reader.fields("log_mu_scale", count);
  model.log_mu_scale.resize(steps);
  for (std::size_t k = 0; k < count; ++k) {
    model.log_mu_scale[static_cast<Index>(k)] = reader.number("log_mu_scale", mu[k]);
    if (std::abs(model.log_mu_scale[static_cast<Index>(k)]) > 30.0) reader.fail("'log_mu_scale' entries must lie in [-30, 30]");
  }
  const std::vector<std::string> extrapolation = reader.fields("extrapolation", count);
  model.extrapolation.resize(steps);
  for (std::size_t k = 0; k < count; ++k) {
    model.extrapolation[static_cast<Index>(k)] = reader.number("extrapolation", extrapolation[k]);
    if (std::abs(model.extrapolation[static_cast<Index>(k)]) > 10.0) reader.fail("'extrapolation' entries must lie in [-10, 10]");
  }
  reader.expect_end();
  model.validate();
  return model;
}

}  // namespace kspin::mimo
