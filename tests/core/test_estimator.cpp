// The Monte Carlo Hamiltonian policy gradient (kspin/core/estimator.hpp, Theorem 1, Eq. 5).
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

#include <array>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("the reward-to-go estimator equals the literal Eq. 5", "[estimator]") {
  Rng rng(1);
  for (Index steps = 1; steps <= 8; ++steps) {
    for (Index segments : {1, 3, 20}) {
      for (Index dimension : {1, 5}) {
        const double gamma = uniform(rng, 0.3, 1.0);
        const Matrix<double> rewards = random_matrix<double>(steps, segments, rng, -1.0, 2.0);
        const Matrix<double> scores = random_matrix<double>(dimension, steps * segments, rng);
        const Vector<double> fast = hamiltonian_policy_gradient(rewards, scores, gamma);
        const Vector<double> literal = hamiltonian_policy_gradient_literal(rewards, scores, gamma);
        INFO("K = " << steps << ", N' = " << segments << ", d = " << dimension);
        CHECK((fast - literal).norm() <= 1e-12 * std::max(literal.norm(), 1e-3));
      }
    }
  }
  // float works too
  const Matrix<float> rewards = Matrix<float>::Ones(4, 2);
  const Matrix<float> scores = Matrix<float>::Ones(3, 8);
  CHECK((hamiltonian_policy_gradient(rewards, scores, 0.5) - hamiltonian_policy_gradient_literal(rewards, scores, 0.5))
            .norm() <= 1e-5f);
}

TEST_CASE("step weights are the discounted reward-to-go from the segment start - over N'", "[estimator]") {
  Rng rng(2);
  const Index steps = 5, segments = 3;
  const double gamma = 0.8;
  const Matrix<double> rewards = random_matrix<double>(steps, segments, rng);
  const Matrix<double> weights = hamiltonian_step_weights(rewards, gamma);
  for (Index i = 0; i < segments; ++i) {
    for (Index j = 0; j < steps; ++j) {
      double to_go = 0, magnitude = 0;  // magnitude: the scale of the rounding error of the sum
      for (Index k = j; k < steps; ++k) {
        to_go += std::pow(gamma, static_cast<double>(k)) * rewards(k, i);
        magnitude += std::pow(gamma, static_cast<double>(k)) * std::abs(rewards(k, i));
      }
      CHECK(std::abs(weights(j, i) - to_go / segments) <= 1e-14 * magnitude / segments);
    }
  }
}

namespace {

// A small tabular MDP: 2 states, 2 actions, random transitions, rewards and start distribution,
// with a softmax policy pi(a|s) = exp(theta_{s,a}) / sum_b exp(theta_{s,b}); theta has 4 entries,
// index s * 2 + a.
struct TabularMdp {
  static constexpr int states = 2, actions = 2;
  std::array<double, states> start{};
  std::array<std::array<std::array<double, states>, actions>, states> transition{};  // P(s'|s,a)
  std::array<std::array<std::array<double, states>, actions>, states> reward{};      // R(s,a,s')

  explicit TabularMdp(Rng& rng) {
    auto u = [&rng] { return uniform(rng, 0.1, 1.0); };
    auto r = [&rng] { return uniform(rng, -1.0, 2.0); };
    const double p0 = u();
    start = {p0 / (p0 + 0.5), 0.5 / (p0 + 0.5)};
    for (int s = 0; s < states; ++s) {
      for (int a = 0; a < actions; ++a) {
        const double q = u(), w = u();
        transition[s][a] = {q / (q + w), w / (q + w)};
        for (int t = 0; t < states; ++t) reward[s][a][t] = r();
      }
    }
  }

  static double policy(const Vector<double>& theta, int s, int a) {
    const double z = std::exp(theta[s * 2]) + std::exp(theta[s * 2 + 1]);
    return std::exp(theta[s * 2 + a]) / z;
  }

  // H(theta) = -E[ sum_{k<K} gamma^k R(s_k, a_k, s_{k+1}) ], by enumerating every trajectory.
  double exact_hamiltonian(const Vector<double>& theta, int steps, double gamma) const {
    double total = 0;
    std::function<void(int, int, double, double)> walk = [&](int k, int s, double probability, double value) {
      if (k == steps) {
        total += probability * value;
        return;
      }
      for (int a = 0; a < actions; ++a) {
        for (int t = 0; t < states; ++t) {
          const double p = probability * policy(theta, s, a) * transition[s][a][t];
          walk(k + 1, t, p, value + std::pow(gamma, k) * reward[s][a][t]);
        }
      }
    };
    for (int s = 0; s < states; ++s) walk(0, s, start[s], 0.0);
    return -total;
  }

  // One segment: per-step rewards (K) and scores grad log pi(a_k|s_k) (4 x K).
  void sample(const Vector<double>& theta, int steps, Rng& rng, Matrix<double>& rewards,
              Matrix<double>& scores) const {
    int s = rng.uniform01() < start[0] ? 0 : 1;
    for (int k = 0; k < steps; ++k) {
      const int a = rng.uniform01() < policy(theta, s, 0) ? 0 : 1;
      const int t = rng.uniform01() < transition[s][a][0] ? 0 : 1;
      rewards(k, 0) = reward[s][a][t];
      scores.col(k).setZero();
      for (int b = 0; b < actions; ++b) scores(s * 2 + b, k) = (a == b ? 1.0 : 0.0) - policy(theta, s, b);
      s = t;
    }
  }
};

// The MDP, segment length, discount and policy parameters shared by the tabular tests.
struct TabularSetup {
  Rng rng{3};
  TabularMdp mdp{rng};
  int steps = 3;
  double gamma = 0.9;
  Vector<double> theta = (Vector<double>(4) << 0.3, -0.4, 1.1, 0.2).finished();

  // The exact gradient of H(theta) = -E[sum_k gamma^k R_k], by differencing the enumeration.
  Vector<double> exact_gradient() const {
    return central_difference_gradient([&](const Vector<double>& t) { return mdp.exact_hamiltonian(t, steps, gamma); },
                                       theta, 1e-5);
  }
};

}  // namespace

TEST_CASE("the estimator is unbiased: 1e5 samples within 4 standard errors of the exact gradient", "[estimator]") {
  TabularSetup setup;
  auto& [rng, mdp, steps, gamma, theta] = setup;
  const Vector<double> exact = setup.exact_gradient();

  const Index samples = 100000;
  Vector<double> sum = Vector<double>::Zero(4), sum_squares = Vector<double>::Zero(4);
  Matrix<double> rewards(steps, 1), scores(4, steps);
  Matrix<double> all_rewards(steps, samples), all_scores(4, steps * samples);
  for (Index i = 0; i < samples; ++i) {
    mdp.sample(theta, steps, rng, rewards, scores);
    all_rewards.col(i) = rewards.col(0);
    all_scores.middleCols(i * steps, steps) = scores;
    const Vector<double> estimate = hamiltonian_policy_gradient(rewards, scores, gamma);
    sum += estimate;
    sum_squares += estimate.cwiseAbs2();
  }
  const Vector<double> mean = sum / static_cast<double>(samples);
  const Vector<double> variance = (sum_squares / static_cast<double>(samples) - mean.cwiseAbs2()) *
                                  (static_cast<double>(samples) / static_cast<double>(samples - 1));
  const Vector<double> standard_error = (variance / static_cast<double>(samples)).cwiseSqrt();
  for (Index p = 0; p < 4; ++p) {
    INFO("parameter " << p << ": mean " << mean[p] << ", exact " << exact[p] << ", s.e. " << standard_error[p]);
    CHECK(standard_error[p] > 0.0);
    CHECK(std::abs(mean[p] - exact[p]) <= 4.0 * standard_error[p]);
  }
  // The batched estimator over all N' segments is the mean of the per-segment ones.
  CHECK((hamiltonian_policy_gradient(all_rewards, all_scores, gamma) - mean).norm() <= 1e-10);
}

TEST_CASE("the connected segment tensor gives exactly the objective that Eq. 5 estimates", "[estimator][tensor]") {
  // Transitions mu = (s, a, t) of the tabular MDP, spins s^k_mu = pi(a|s) P(t|s,a) at every step k:
  // the engine's chain energy with sign -1 is H(theta) = -E[sum_k gamma^k R_k] over 3-step
  // trajectories, and its gradient through the policy is the exact gradient the estimator is
  // unbiased for.
  TabularSetup setup;
  const auto& [rng, mdp, steps, gamma, theta] = setup;
  std::vector<Transition> transitions;
  Vector<double> rewards(8);
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 2; ++a)
      for (int t = 0; t < 2; ++t) {
        rewards[static_cast<Index>(transitions.size())] = mdp.reward[s][a][t];
        transitions.push_back({s, t});
      }
  const Vector<double> start = Eigen::Map<const Vector<double>>(mdp.start.data(), 2);
  const auto hamiltonian = make_hamiltonian(connected_segment_tensor(transitions, start, rewards, gamma, -1.0));
  auto spins_of = [&](const Vector<double>& t) {
    Matrix<double> spins(8, steps);
    for (int s = 0; s < 2; ++s)
      for (int a = 0; a < 2; ++a)
        for (int u = 0; u < 2; ++u) spins.row((s * 2 + a) * 2 + u).setConstant(TabularMdp::policy(t, s, a) * mdp.transition[s][a][u]);
    return spins;
  };
  CHECK(energy(hamiltonian, spins_of(theta)) == Approx(mdp.exact_hamiltonian(theta, steps, gamma)).epsilon(1e-13));
  // Chain rule through the softmax: d s_mu / d theta_{s,b} = P(t|s,a) pi(a|s) (delta_ab - pi(b|s)).
  const Matrix<double> spin_gradient = gradient(hamiltonian, spins_of(theta));
  Vector<double> through_spins = Vector<double>::Zero(4);
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 2; ++a)
      for (int u = 0; u < 2; ++u)
        for (int b = 0; b < 2; ++b) {
          const double d = mdp.transition[s][a][u] * TabularMdp::policy(theta, s, a) *
                           ((a == b ? 1.0 : 0.0) - TabularMdp::policy(theta, s, b));
          through_spins[s * 2 + b] += d * spin_gradient.row((s * 2 + a) * 2 + u).sum();
        }
  CHECK((through_spins - setup.exact_gradient()).norm() <= 1e-8);

  REQUIRE_INVALID(connected_segment_tensor({{0, 2}}, start, Vector<double>::Ones(1), gamma), "transitions[0]", "state");
  REQUIRE_INVALID(connected_segment_tensor(transitions, start, Vector<double>::Ones(3), gamma), "rewards", "8");
  REQUIRE_INVALID(connected_segment_tensor(transitions, Vector<double>::Constant(2, -0.5), rewards, gamma), "start",
                  "non-negative");
  REQUIRE_INVALID(connected_segment_tensor({}, start, Vector<double>(0), gamma), "transitions", "empty");
}

TEST_CASE("the surrogate loss -sum w log pi has the estimator as its gradient", "[estimator]") {
  // Segments of a 3-action bandit-like softmax policy with fixed (state, action) samples.
  Rng rng(4);
  const Index steps = 4, segments = 6, actions = 3;
  const double gamma = 0.95;
  const Vector<double> theta = random_vector<double>(actions, rng);
  std::vector<int> chosen(static_cast<std::size_t>(steps * segments));
  for (int& a : chosen) a = static_cast<int>(rng.uniform_index(actions));
  const Matrix<double> rewards = random_matrix<double>(steps, segments, rng);
  auto log_pi = [&](const Vector<double>& t, int a) {
    return t[a] - std::log(t.array().exp().sum());
  };
  Matrix<double> scores(actions, steps * segments);
  const Vector<double> pi = theta.array().exp() / theta.array().exp().sum();
  for (Index c = 0; c < steps * segments; ++c) {
    scores.col(c) = -pi;
    scores(chosen[static_cast<std::size_t>(c)], c) += 1.0;
  }
  const Matrix<double> weights = hamiltonian_step_weights(rewards, gamma);
  auto surrogate = [&](const Vector<double>& t) {
    double loss = 0;
    for (Index i = 0; i < segments; ++i)
      for (Index j = 0; j < steps; ++j) loss -= weights(j, i) * log_pi(t, chosen[static_cast<std::size_t>(i * steps + j)]);
    return loss;
  };
  const Vector<double> numeric = central_difference_gradient(surrogate, theta);
  CHECK((numeric - hamiltonian_policy_gradient(rewards, scores, gamma)).norm() <= 1e-8);
}

TEST_CASE("bad estimator input throws std::invalid_argument naming the parameter", "[estimator][errors]") {
  const Matrix<double> rewards = Matrix<double>::Ones(3, 2);
  const Matrix<double> scores = Matrix<double>::Ones(4, 6);
  REQUIRE_INVALID(hamiltonian_policy_gradient(Matrix<double>(0, 2), Matrix<double>(4, 0), 0.9), "K >= 1");
  REQUIRE_INVALID(hamiltonian_policy_gradient(Matrix<double>(3, 0), Matrix<double>(4, 0), 0.9), "N' >= 1");
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, scores, 0.0), "gamma", "(0, 1]");
  REQUIRE_INVALID(hamiltonian_policy_gradient_literal(rewards, scores, 1.01), "gamma");
  REQUIRE_INVALID(hamiltonian_step_weights(rewards, -1.0), "hamiltonian_step_weights", "gamma");
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, Matrix<double>::Ones(4, 5), 0.9), "scores", "6 columns");
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, Matrix<double>(0, 6), 0.9), "scores", "d >= 1");
  Matrix<double> nan_rewards = rewards;
  nan_rewards(1, 1) = std::nan("");
  REQUIRE_INVALID(hamiltonian_policy_gradient(nan_rewards, scores, 0.9), "rewards", "NaN");
  Matrix<double> inf_scores = scores;
  inf_scores(0, 0) = -std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(hamiltonian_policy_gradient_literal(rewards, inf_scores, 0.9), "scores", "Inf");
}

TEST_CASE("scores computed on demand: the same estimate with N'K instead of N'K(K+1)/2 evaluations", "[estimator]") {
  Rng rng(5);
  const Index steps = 6, segments = 4, dimension = 3;
  const double gamma = 0.9;
  const Matrix<double> rewards = random_matrix<double>(steps, segments, rng);
  const Matrix<double> scores = random_matrix<double>(dimension, steps * segments, rng);
  Index calls = 0;
  auto score = [&](Index i, Index j, VectorRef<double> out) {
    ++calls;
    out = scores.col(i * steps + j);
  };
  const Vector<double> stored = hamiltonian_policy_gradient(rewards, scores, gamma);
  const Vector<double> fast = hamiltonian_policy_gradient(rewards, score, dimension, gamma);
  CHECK(calls == segments * steps);
  calls = 0;
  const Vector<double> literal = hamiltonian_policy_gradient_literal(rewards, score, dimension, gamma);
  CHECK(calls == segments * steps * (steps + 1) / 2);
  CHECK((fast - stored).norm() <= 1e-13);
  CHECK((literal - stored).norm() <= 1e-13);

  auto poisoned = [&](Index i, Index j, VectorRef<double> out) {
    out = scores.col(i * steps + j);
    if (i == 2 && j == 3) out[1] = std::nan("");
  };
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, poisoned, dimension, gamma), "score function", "NaN");
  REQUIRE_INVALID(hamiltonian_policy_gradient_literal(rewards, poisoned, dimension, gamma), "score function");
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, score, 0, gamma), "dimension");
}

TEST_CASE("finite input whose estimate overflows throws in every form", "[estimator][errors]") {
  const Matrix<double> rewards = Matrix<double>::Constant(2, 1, 1e300);
  const Matrix<double> scores = Matrix<double>::Constant(1, 2, 1e300);
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, scores, 1.0), "not finite");
  REQUIRE_INVALID(hamiltonian_policy_gradient_literal(rewards, scores, 1.0), "not finite");
  auto score = [&](Index i, Index j, VectorRef<double> out) { out = scores.col(i * 2 + j); };
  REQUIRE_INVALID(hamiltonian_policy_gradient(rewards, score, 1, 1.0), "not finite");
}
