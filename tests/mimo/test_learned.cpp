#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace kspin;
using namespace kspin::mimo;

namespace {
LearnedTrainingParameters small_training() {
  LearnedTrainingParameters parameters;
  parameters.steps = 3;
  parameters.training_channels = 8;
  parameters.iterations = 6;
  return parameters;
}

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("kspin_mimo_test_" + name)).string();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}
}  // namespace

TEST_CASE("training raises the mean Eq. 28 objective and is reproducible", "[mimo][learned]") {
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  LearnedTrainingReport report;
  const LearnedBeamformer model = train_learned_beamformer(4, 4, budget, small_training(), &report);
  CHECK(report.final_objective > report.initial_objective);
  CHECK(model.steps() == 3);
  const LearnedBeamformer again = train_learned_beamformer(4, 4, budget, small_training());
  CHECK(again.log_mu_scale == model.log_mu_scale);
  CHECK(again.extrapolation == model.extrapolation);
  // The curriculum (MMSE-surrogate warm-up) changes the path of training.
  LearnedTrainingParameters curriculum = small_training();
  curriculum.warmup_iterations = 3;
  const LearnedBeamformer warmed = train_learned_beamformer(4, 4, budget, curriculum);
  CHECK(warmed.log_mu_scale != model.log_mu_scale);
}

TEST_CASE("the training objective is Eq. 28 of the unrolled iterates", "[mimo][learned]") {
  Rng rng(3);
  const LinkBudget budget = LinkBudget::from_snr_db(20.0);
  const std::vector<ComplexMatrix> channels{random_channel(3, 3, rng), random_channel(3, 3, rng)};
  LearnedObjective objective(channels, 3, 3, budget, 2);
  Vector<double> theta(4);
  theta << 0.3, -0.2, 0.5, 0.1;
  // Unroll by hand: K = 1 and K = 2 prefixes of the same update give W^1 and W^2.
  const LearnedBeamformer model = objective.model(theta);
  double expected = 0.0;
  for (const ComplexMatrix& s : channels) {
    LearnedWorkspace work;
    work.record_trace = true;
    learned_beamform(model, s, work);
    const std::vector<ComplexMatrix>& trace = work.trace;
    REQUIRE(trace.size() == 3);
    // Each iterate from the one before by the step written out densely (a general LU solve of
    // (D G + mu I) X~ = diag(v u), not the library's Hermitian form): receivers u_m = A_mm / T_m,
    // weights v_m = T_m / I_m, D = diag(v_m |u_m|^2), mu = e^{theta_mu,k} sigma^2 tr D / P, then
    // Y = X~ + beta_k (X~ - X^k) scaled to tr(Y^H G Y) = P (A = G X, T and I of Eq. 23).
    const ComplexMatrix gram = s.adjoint() * s;
    for (std::size_t k = 0; k + 1 < trace.size(); ++k) {
      const ComplexMatrix& x = trace[k];
      const ComplexMatrix a = gram * x;
      ComplexMatrix d = ComplexMatrix::Zero(3, 3), target = ComplexMatrix::Zero(3, 3);
      for (Index m = 0; m < 3; ++m) {
        double interference = budget.noise_variance;
        for (Index i = 0; i < 3; ++i)
          if (i != m) interference += std::norm(a(m, i));
        const double total = interference + std::norm(a(m, m));
        const Complex u = a(m, m) / total;
        const double v = total / interference;
        d(m, m) = v * std::norm(u);
        target(m, m) = v * u;
      }
      const double mu = std::exp(model.log_mu_scale[static_cast<Index>(k)]) * budget.noise_variance * d.trace().real() / budget.power;
      const ComplexMatrix step = (d * gram + mu * ComplexMatrix::Identity(3, 3)).partialPivLu().solve(target);
      const ComplexMatrix y = step + model.extrapolation[static_cast<Index>(k)] * (step - x);
      const double power = (y.adjoint() * gram * y).trace().real();
      const ComplexMatrix next = std::sqrt(budget.power / power) * y;
      CHECK((trace[k + 1] - next).norm() < 1e-9 * next.norm());
    }
    for (std::size_t k = 1; k < trace.size(); ++k) {
      const ComplexMatrix w = s * trace[k];
      CHECK(transmit_power(w) == Approx(budget.power));
      expected += sum_rate(s, w);
    }
  }
  CHECK(objective.mean_objective(theta, false) == Approx(expected / 2.0).epsilon(1e-12));
}

TEST_CASE("the untrained learned steps themselves improve on MMSE", "[mimo][learned]") {
  Rng rng(13);
  const LinkBudget budget = LinkBudget::from_snr_db(20.0);
  const LearnedBeamformer model = LearnedBeamformer::untrained(4, 4, budget, 4);
  LearnedWorkspace work;
  work.record_trace = true;
  int improved = 0;
  for (int c = 0; c < 20; ++c) {
    const ComplexMatrix s = random_channel(4, 4, rng);
    const LearnedResult result = learned_beamform(model, s, work);
    CHECK(result.status == Status::completed);
    CHECK(transmit_power(result.beamformer) <= budget.power);
    CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)).epsilon(1e-10));
    // The last iterate W^K, not the kept best: the K steps must move uphill from MMSE.
    REQUIRE(work.trace.size() == 5);
    const ComplexMatrix last = s * work.trace.back();
    CHECK(result.final_sum_rate == Approx(sum_rate(s, last)).epsilon(1e-10));
    if (result.final_sum_rate > sum_rate(s, mmse_beamformer(s, budget)) + 1e-6) ++improved;
  }
  // Measured: W^K beats MMSE on 20/20 of these channels (4 steps, 20 dB); asks >= 17 of 20.
  CHECK(improved >= 17);
  REQUIRE_INVALID(learned_beamform(model, random_channel(4, 3, rng)), "learned_beamform", "trained for N = 4");
  ComplexMatrix nan_channel = random_channel(4, 4, rng);
  nan_channel(0, 0) = Complex(std::nan(""), 1.0);
  REQUIRE_INVALID(learned_beamform(model, nan_channel), "channel (S) contains NaN");
}

TEST_CASE("learned parameters save and load exactly", "[mimo][learned]") {
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  const LearnedBeamformer model = train_learned_beamformer(3, 2, budget, small_training());
  const std::string path = temporary_path("roundtrip.txt");
  save_learned_beamformer(model, path);
  const LearnedBeamformer loaded = load_learned_beamformer(path);
  CHECK(loaded.antennas == 3);
  CHECK(loaded.users == 2);
  CHECK(loaded.budget.power == model.budget.power);
  CHECK(loaded.log_mu_scale == model.log_mu_scale);
  CHECK(loaded.extrapolation == model.extrapolation);
  std::remove(path.c_str());
}

TEST_CASE("a bad model file is an error naming the file and line", "[mimo][learned][errors]") {
  const std::string path = temporary_path("bad.txt");
  const std::string good_head = "kspin-mimo-learned 1\nantennas 4\nusers 4\npower 10\nnoise_variance 1\nsteps 2\n";
  write_file(path, "kspin-mimo-learned 2\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":1:", "unsupported version '2'");
  write_file(path, "something else\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":1:", "expected 'kspin-mimo-learned'");
  write_file(path, "kspin-mimo-learned 1\nantennas 4\nusers 4\npower abc\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":4:", "'power' has a bad number 'abc'");
  write_file(path, good_head + "log_mu_scale 0.1\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":7:", "'log_mu_scale' needs 2 value(s), got 1");
  write_file(path, good_head + "log_mu_scale 0.1 0.2\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":8:", "expected 'extrapolation', found the end of the file");
  write_file(path, good_head + "log_mu_scale 0.1 nan\nextrapolation 0 0\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":7:", "bad number 'nan'");
  write_file(path, good_head + "log_mu_scale 0.1 0.2\nextrapolation 0 0\nmore\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":9:", "unexpected content");
  write_file(path, "kspin-mimo-learned 1\nantennas 2.5\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":2:", "'antennas' must be an integer");
  // Well-formed but outside the model's ranges (a wrong-size theta is caught by the reader).
  write_file(path, good_head + "log_mu_scale 0.1 40\nextrapolation 0 0\n");
  REQUIRE_INVALID(load_learned_beamformer(path), path + ":7:", "'log_mu_scale' entries must lie in [-30, 30]");
  std::remove(path.c_str());
}

TEST_CASE("a model file that cannot be opened or written is an I/O error", "[mimo][learned][errors]") {
  const std::string missing = temporary_path("missing.txt");
  std::remove(missing.c_str());
  REQUIRE_RUNTIME_ERROR(load_learned_beamformer(missing), "load_learned_beamformer", "cannot open '" + missing + "'");
  const LearnedBeamformer model = LearnedBeamformer::untrained(2, 2, LinkBudget{}, 2);
  const std::string unwritable = temporary_path("no_such_directory/model.txt");
  REQUIRE_RUNTIME_ERROR(save_learned_beamformer(model, unwritable), unwritable + ": save_learned_beamformer",
                        "cannot open the file for writing");
  // A bad model is still bad input, before any file is touched.
  LearnedBeamformer bad = model;
  bad.extrapolation.resize(1);
  REQUIRE_INVALID(save_learned_beamformer(bad, unwritable), "LearnedBeamformer", "extrapolation must have K = 2");
}

TEST_CASE("the trained step beats its untrained start on held-out channels", "[mimo][learned]") {
  const LinkBudget budget = LinkBudget::from_snr_db(20.0);
  LearnedTrainingParameters parameters;
  parameters.steps = 3;
  parameters.training_channels = 16;
  parameters.iterations = 15;
  parameters.seed = 7;
  LearnedTrainingReport report;
  const LearnedBeamformer model = train_learned_beamformer(4, 4, budget, parameters, &report);
  CHECK(report.status == Status::completed);
  // Held-out channels: another seed than the training channels'.
  Rng rng(1001);
  std::vector<ComplexMatrix> held_out;
  for (int c = 0; c < 20; ++c) held_out.push_back(random_channel(4, 4, rng));
  LearnedObjective objective(held_out, 4, 4, budget, parameters.steps);
  Vector<double> theta(2 * parameters.steps);
  theta << model.log_mu_scale, model.extrapolation;
  const double trained = objective.mean_objective(theta, false);
  const double untrained = objective.mean_objective(Vector<double>::Zero(theta.size()), false);
  // Measured: mean Eq. 28 over the 20 held-out channels 54.70 trained vs 53.84 untrained
  // (training objective 55.37 -> 55.72); asks for a gain of >= 0.3 bit/s/Hz.
  CHECK(trained >= untrained + 0.3);
  int wins = 0;
  for (const ComplexMatrix& s : held_out) {
    LearnedObjective one({s}, 4, 4, budget, parameters.steps);
    if (one.mean_objective(theta, false) > one.mean_objective(Vector<double>::Zero(theta.size()), false)) ++wins;
  }
  // Measured: Eq. 28 higher on 9/20 held-out channels: the trained theta gains a lot on some
  // channels and loses a little on others, so the mean above is the main check; asks >= 6.
  CHECK(wins >= 6);
}

TEST_CASE("learned-mode parameters are validated", "[mimo][learned][errors]") {
  LearnedTrainingParameters parameters;
  parameters.steps = 0;
  REQUIRE_INVALID(parameters.validate(), "LearnedTrainingParameters", "steps");
  parameters = {};
  parameters.finite_difference_step = 0.0;
  REQUIRE_INVALID(train_learned_beamformer(2, 2, LinkBudget{}, parameters), "finite_difference_step");
  LearnedBeamformer model = LearnedBeamformer::untrained(2, 2, LinkBudget{}, 2);
  model.extrapolation.resize(3);
  REQUIRE_INVALID(model.validate(), "LearnedBeamformer", "extrapolation must have K = 2");
}

TEST_CASE("a user with a zero channel takes the explicit-product path of the learned step", "[mimo][learned]") {
  Rng rng(17);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  ComplexMatrix s = random_channel(4, 4, rng);
  s.col(2).setZero();  // user 2 receives nothing: u_2 = 0 and d_2 = 0
  LearnedBeamformer model = LearnedBeamformer::untrained(4, 4, budget, 3);
  model.extrapolation.setConstant(0.5);
  LearnedWorkspace work;
  const LearnedResult result = learned_beamform(model, s, work);
  CHECK(result.beamformer.allFinite());
  CHECK(transmit_power(result.beamformer) <= budget.power);
  CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)).epsilon(1e-10));
  CHECK(result.status == Status::completed);
  CHECK(std::isfinite(result.final_sum_rate));
}
