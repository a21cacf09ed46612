// Optimizers and callbacks (kspin/core/optimize.hpp), and a replica minimization end to end.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

#include <sstream>

using namespace kspin;
using namespace kspin::testing;

namespace {
// f(x) = 1/2 (x - c)^T A (x - c) with A symmetric positive definite; minimum 0 at c.
struct Quadratic {
  Matrix<double> a;
  Vector<double> center;
  double evaluate_with_gradient(const Vector<double>& x, Vector<double>& g) {
    const Vector<double> d = x - center;
    g = a * d;
    return 0.5 * d.dot(a * d);
  }
};

Quadratic make_quadratic(Index n, Rng& rng) {
  const Matrix<double> m = random_matrix<double>(n, n, rng);
  return {m * m.transpose() + Matrix<double>::Identity(n, n), random_vector<double>(n, rng)};
}

// Only evaluate + gradient (the optimizer fills in the combined call).
struct SplitQuadratic {
  Vector<double> center;
  double evaluate(const Vector<double>& x) { return 0.5 * (x - center).squaredNorm(); }
  void gradient(const Vector<double>& x, Vector<double>& g) { g = x - center; }
};

// |W - target|^2 over complex W, kept in the power ball by the problem's project().
struct ComplexDistance {
  Matrix<std::complex<double>> target;
  ComplexPowerBall<std::complex<double>> ball{1.0};
  double evaluate_with_gradient(const Matrix<std::complex<double>>& w, Matrix<std::complex<double>>& g) {
    g = 2.0 * (w - target);  // Wirtinger: d/dRe + i d/dIm of |w - t|^2
    return (w - target).squaredNorm();
  }
  void project(Matrix<std::complex<double>>& w) const { ball.project(w); }
};
}  // namespace

TEST_CASE("Adam and momentum SGD minimize a convex quadratic", "[optimize]") {
  Rng rng(1);
  Quadratic problem = make_quadratic(5, rng);
  SECTION("Adam") {
    AdamParameters parameters;
    parameters.learning_rate = 0.05;
    parameters.max_iterations = 5000;
    parameters.gradient_tolerance = 1e-9;
    Vector<double> x = Vector<double>::Zero(5);
    const OptimizationResult result = Adam(parameters).optimize(problem, x);
    CHECK(result.status == Status::converged);
    CHECK((x - problem.center).norm() <= 1e-8);
    CHECK(result.value == Approx(0.0).margin(1e-15));
  }
  for (bool nesterov : {false, true}) {
    SgdParameters parameters;
    parameters.learning_rate = 0.01;
    parameters.nesterov = nesterov;
    parameters.max_iterations = 20000;
    parameters.gradient_tolerance = 1e-9;
    Vector<double> x = Vector<double>::Zero(5);
    const OptimizationResult result = MomentumSgd(parameters).optimize(problem, x);
    INFO("nesterov " << nesterov);
    CHECK(result.status == Status::converged);
    CHECK((x - problem.center).norm() <= 1e-8);
  }
  SplitQuadratic split{Vector<double>::Constant(3, 2.0)};
  Vector<double> y = Vector<double>::Zero(3);
  AdamParameters fast;
  fast.learning_rate = 0.1;
  fast.max_iterations = 3000;
  Adam(fast).optimize(split, y);
  CHECK((y - split.center).norm() <= 1e-6);
}

TEST_CASE("complex coordinates: the nearest point of the power ball by projection and by parametrization", "[optimize]") {
  using C = std::complex<double>;
  Rng rng(2);
  ComplexDistance problem{random_matrix<C>(3, 2, rng, -2.0, 2.0)};
  REQUIRE(problem.target.colwise().squaredNorm().minCoeff() > 1.0);
  // The ball is per column (per replica): the nearest feasible point is each target column
  // scaled onto the unit sphere.
  auto check_nearest = [&](const Matrix<C>& w) {
    for (Index k = 0; k < 2; ++k) {
      CHECK(w.col(k).squaredNorm() <= 1.0 + 1e-12);
      CHECK((w.col(k) - problem.target.col(k).normalized()).norm() <= 1e-6);
    }
  };
  SECTION("projected momentum SGD (project() after every step)") {
    SgdParameters parameters;
    parameters.learning_rate = 0.02;
    parameters.max_iterations = 2000;
    Matrix<C> w = Matrix<C>::Zero(3, 2);
    MomentumSgd(parameters).optimize(problem, w);
    check_nearest(w);
  }
  // A SpinProblem of |w - t|^2 on one replica, over the power ball of the given mode.
  auto distance_problem = [](const Vector<C>& t, ComplexPowerBall<C>::Rescale mode) {
    auto squared = make_local_energy<C>(3, [t](ConstVectorRef<C> w, VectorRef<C> g) {
      g = 2.0 * (w - t);
      return (w - t).squaredNorm();
    });
    return make_problem(make_hamiltonian(NoCoupling<C>(3), squared), ComplexPowerBall<C>(1.0, mode));
  };
  auto start = [] {
    Matrix<C> v = Matrix<C>::Zero(3, 1);
    v(0, 0) = C(0.01, 0.0);
    return v;
  };
  SECTION("Adam through the ball and sphere parametrizations (no projection)") {
    AdamParameters parameters;
    parameters.learning_rate = 0.02;
    parameters.max_iterations = 3000;
    for (Index k = 0; k < 2; ++k) {
      const Vector<C> outside = problem.target.col(k);
      const Vector<C> inside = 0.3 * outside.normalized();
      for (auto mode : {ComplexPowerBall<C>::Rescale::outside_only, ComplexPowerBall<C>::Rescale::always}) {
        auto parametrized = distance_problem(outside, mode);
        Matrix<C> v = start();
        Adam(parameters).optimize(parametrized, v);
        parametrized.evaluate(v);
        CHECK(parametrized.spins().squaredNorm() <= 1.0 + 1e-12);
        CHECK((parametrized.spins().col(0) - outside.normalized()).norm() <= 1e-6);
      }
      // An optimum inside the ball: the ball parametrization reaches it.
      auto ball = distance_problem(inside, ComplexPowerBall<C>::Rescale::outside_only);
      Matrix<C> v = start();
      Adam(parameters).optimize(ball, v);
      ball.evaluate(v);
      CHECK((ball.spins().col(0) - inside).norm() <= 1e-6);
    }
  }
  SECTION("projected(spin_problem) with momentum SGD") {
    SgdParameters parameters;
    parameters.learning_rate = 0.02;
    parameters.max_iterations = 2000;
    for (Index k = 0; k < 2; ++k) {
      auto spin_problem = distance_problem(problem.target.col(k), ComplexPowerBall<C>::Rescale::outside_only);
      auto with_projection = projected(spin_problem);
      Matrix<C> w = start();
      MomentumSgd(parameters).optimize(with_projection, w);
      CHECK(w.squaredNorm() <= 1.0 + 1e-12);  // the iterate itself stays feasible
      CHECK((w.col(0) - problem.target.col(k).normalized()).norm() <= 1e-6);
      // the wrapper owns its copy: the spins of its last evaluation are the feasible iterate's
      CHECK((with_projection.problem().spins() - w).norm() <= 1e-12);
    }
  }
}

TEST_CASE("one and two optimizer steps match the closed-form updates", "[optimize]") {
  // f(x) = 1/2 |x - c|^2 in 2-D: gradient x - c, so every step can be written out by hand.
  SplitQuadratic problem{Vector<double>::Constant(2, 1.0)};
  problem.center << 1.0, -2.0;
  const Vector<double> x0 = Vector<double>::Zero(2);
  const Vector<double> g0 = x0 - problem.center;

  AdamParameters adam;
  adam.learning_rate = 0.1;
  adam.beta1 = 0.8;
  adam.beta2 = 0.9;
  adam.epsilon = 1e-3;
  adam.max_iterations = 2;
  Vector<double> x = x0;
  Adam(adam).optimize(problem, x);
  // t = 1: m = 0.2 g0, v = 0.1 g0^2; bias-corrected m^ = g0, v^ = g0^2.
  Vector<double> m = 0.2 * g0, v = 0.1 * g0.cwiseAbs2();
  Vector<double> expected = x0.array() - 0.1 * (m.array() / 0.2) / ((v.array() / 0.1).sqrt() + 1e-3);
  const Vector<double> g1 = expected - problem.center;
  m = 0.8 * m + 0.2 * g1;
  v = 0.9 * v + 0.1 * g1.cwiseAbs2();
  expected = expected.array() - 0.1 * (m.array() / (1 - 0.8 * 0.8)) / ((v.array() / (1 - 0.9 * 0.9)).sqrt() + 1e-3);
  CHECK((x - expected).norm() <= 1e-15);

  for (bool nesterov : {false, true}) {
    SgdParameters sgd;
    sgd.learning_rate = 0.1;
    sgd.momentum = 0.5;
    sgd.nesterov = nesterov;
    sgd.max_iterations = 2;
    Vector<double> y = x0;
    MomentumSgd(sgd).optimize(problem, y);
    Vector<double> velocity = g0;  // t = 1
    Vector<double> y1 = x0 - 0.1 * (nesterov ? Vector<double>(g0 + 0.5 * velocity) : velocity);
    const Vector<double> gy1 = y1 - problem.center;
    velocity = 0.5 * velocity + gy1;  // t = 2
    const Vector<double> y2 = y1 - 0.1 * (nesterov ? Vector<double>(gy1 + 0.5 * velocity) : velocity);
    INFO("nesterov " << nesterov);
    CHECK((y - y2).norm() <= 1e-15);
  }
}

TEST_CASE("callbacks: keep best - early stop - step log - progress line and a user stop", "[optimize][callbacks]") {
  Rng rng(3);
  Quadratic problem = make_quadratic(4, rng);
  AdamParameters parameters;
  parameters.learning_rate = 0.5;  // large: the value oscillates, so the best is not the last
  parameters.max_iterations = 200;
  Vector<double> x = Vector<double>::Zero(4);
  KeepBest<> best;  // a Matrix<double> keeps the best Vector<double> too
  StepLog log;
  std::ostringstream progress;
  ProgressLine line(progress, 50);
  const OptimizationResult result = Adam(parameters).optimize(problem, x, best, log, line);
  CHECK(result.status == Status::iteration_limit);
  CHECK(result.iterations == 200);
  REQUIRE(log.records.size() == 201);
  double lowest = std::numeric_limits<double>::infinity();
  Index lowest_at = -1;
  for (const auto& record : log.records) {
    if (record.value < lowest) {
      lowest = record.value;
      lowest_at = record.iteration;
    }
  }
  CHECK(best.best_value == lowest);
  CHECK(best.best_iteration == lowest_at);
  Vector<double> g(4);
  REQUIRE(best.best_x.cols() == 1);
  CHECK(problem.evaluate_with_gradient(best.best_x.col(0), g) == best.best_value);
  CHECK(log.records.back().value == result.value);
  std::ostringstream csv;
  log.write_csv(csv);
  CHECK(csv.str().rfind("iteration,value,gradient_norm\n0,", 0) == 0);
  const std::string printed = progress.str();
  CHECK(printed.find("iteration 0 ") != std::string::npos);
  CHECK(printed.find("iteration 200 ") != std::string::npos);
  CHECK(printed.find("done: iteration_limit after 200 iterations") != std::string::npos);

  SECTION("early stop at min loss") {
    SgdParameters tiny;
    tiny.learning_rate = 1e-300;  // no progress at all
    tiny.momentum = 0.0;
    Vector<double> z = Vector<double>::Zero(4);
    EarlyStopAtMinLoss stop(5);
    const OptimizationResult stopped = MomentumSgd(tiny).optimize(problem, z, stop);
    CHECK(stopped.status == Status::stopped_by_callback);
    CHECK(stopped.iterations == 5);
  }
  SECTION("a user callback that returns true stops the run at that point") {
    struct StopAt {
      Index at;
      bool on_step(const StepInfo<Vector<double>>& step) const { return step.iteration == at; }
    } stop_at{7};
    Vector<double> z = Vector<double>::Zero(4);
    const OptimizationResult stopped = Adam(parameters).optimize(problem, z, stop_at);
    CHECK(stopped.status == Status::stopped_by_callback);
    CHECK(stopped.iterations == 7);
    Vector<double> gz(4);
    CHECK(problem.evaluate_with_gradient(z, gz) == stopped.value);
  }
  SECTION("zero iterations evaluates once and does not move") {
    AdamParameters none = parameters;
    none.max_iterations = 0;
    Vector<double> z = Vector<double>::Ones(4);
    const OptimizationResult once = Adam(none).optimize(problem, z);
    CHECK(once.iterations == 0);
    CHECK(z == Vector<double>::Ones(4));
    Vector<double> g1(4);
    CHECK(once.value == problem.evaluate_with_gradient(z, g1));  // the value at the start
  }
}

TEST_CASE("a diverging run stops with Status::non_finite", "[optimize]") {
  // f(x) = -exp(x): descending it runs x off to +infinity until exp overflows.
  struct Exploding {
    double evaluate_with_gradient(const Vector<double>& x, Vector<double>& g) {
      g = -x.array().exp().matrix();
      return -x.array().exp().sum();
    }
  } exploding;
  SgdParameters parameters;
  parameters.learning_rate = 0.9;
  parameters.momentum = 0.0;
  Vector<double> x = Vector<double>::Constant(1, 1.0);
  const OptimizationResult result = MomentumSgd(parameters).optimize(exploding, x);
  CHECK(result.status == Status::non_finite);
  CHECK(result.iterations < 1000);
}

TEST_CASE("optimizer parameters validate every field by name", "[optimize][errors]") {
  AdamParameters adam;
  adam.learning_rate = 0;
  REQUIRE_INVALID(Adam{adam}, "AdamParameters", "learning_rate");
  adam = {};
  adam.beta1 = 1.0;
  REQUIRE_INVALID(adam.validate(), "beta1");
  adam = {};
  adam.beta2 = -0.1;
  REQUIRE_INVALID(adam.validate(), "beta2");
  adam = {};
  adam.epsilon = std::nan("");
  REQUIRE_INVALID(adam.validate(), "epsilon");
  adam = {};
  adam.max_iterations = -1;
  REQUIRE_INVALID(adam.validate(), "max_iterations");
  adam = {};
  adam.gradient_tolerance = -1;
  REQUIRE_INVALID(adam.validate(), "gradient_tolerance");
  SgdParameters sgd;
  sgd.momentum = 1.0;
  REQUIRE_INVALID(MomentumSgd{sgd}, "SgdParameters", "momentum");
  sgd = {};
  sgd.learning_rate = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(sgd.validate(), "learning_rate");
  std::ostringstream sink;
  REQUIRE_INVALID(ProgressLine(sink, 0), "ProgressLine", "every");
  REQUIRE_INVALID(EarlyStopAtMinLoss(0), "EarlyStopAtMinLoss", "patience");
  Rng rng(4);
  Quadratic problem = make_quadratic(2, rng);
  Vector<double> empty(0);
  REQUIRE_INVALID(Adam().optimize(problem, empty), "optimize", "x");
}

TEST_CASE("replica minimization with Adam on Box spins reaches the brute-force maximum cut", "[optimize][integration]") {
  Rng rng(5);
  const Index n = 12, replicas = 4;
  const auto edges = random_edges(n, 0.4, rng, false);
  // Brute force over all 2^n partitions.
  double best_cut = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    double cut = 0;
    for (const auto& e : edges) cut += (((mask >> e.u) ^ (mask >> e.v)) & 1u) ? e.weight : 0.0;
    best_cut = std::max(best_cut, cut);
  }
  GraphCouplingParameters coupling;
  coupling.gamma = 0.9;
  coupling.normalization = CouplingNormalization::spectral_radius;
  const auto tensor = graph_replica_tensor(n, edges, coupling);
  auto problem = make_problem(make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency())), Box<double>{});
  AdamParameters parameters;
  parameters.learning_rate = 0.05;
  parameters.max_iterations = 300;
  double found = 0;
  for (int start = 0; start < 8; ++start) {
    Matrix<double> theta = random_matrix<double>(n, replicas, rng, -0.1, 0.1);
    Adam(parameters).optimize(problem, theta);
    problem.evaluate(theta);
    const Matrix<double> rounded = round_spins(Box<double>{}, problem.spins());
    for (Index k = 0; k < replicas; ++k) {
      double cut = 0;
      for (const auto& e : edges) cut += e.weight * (1.0 - rounded(e.u, k) * rounded(e.v, k)) / 2.0;
      found = std::max(found, cut);
    }
  }
  CHECK(found == best_cut);
}
