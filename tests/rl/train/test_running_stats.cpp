// Running statistics (kspin/rl/train/running_stats.hpp) against two-pass formulas.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

TEST_CASE("batch-merged mean and variance equal those of all data with the prior weight", "[rl][running-stats]") {
  kspin::Rng gen(1);
  RunningMeanStd stats = make_running_mean_std(2, 1e-4);
  Matrix<double> all(2, 0);
  for (Index batch : {1, 7, 30}) {
    const Matrix<double> data = random_matrix<double>(2, batch, gen, -3.0, 5.0);
    update(stats, data);
    Matrix<double> grown(2, all.cols() + batch);
    grown << all, data;
    all = grown;
  }
  // the prior is a pseudo-sample of weight 1e-4 with mean 0 and variance 1
  const double n = static_cast<double>(all.cols()), w = 1e-4;
  for (Index i = 0; i < 2; ++i) {
    const double mean = all.row(i).sum() / (n + w);
    const double second = (all.row(i).array().square().sum() + w * (1.0 + 0.0)) / (n + w);
    CHECK(stats.mean[i] == Approx(mean).epsilon(1e-12));
    CHECK(stats.variance[i] == Approx(second - mean * mean).epsilon(1e-10));
  }
  CHECK(stats.count == Approx(n + w));
  Matrix<double> out(2, all.cols());
  normalize(stats, all, out, 1.0);
  CHECK(out.cwiseAbs().maxCoeff() <= 1.0);
  normalize(stats, all, out, 100.0);
  CHECK(out(1, 3) == Approx((all(1, 3) - stats.mean[1]) / std::sqrt(stats.variance[1] + 1e-8)).epsilon(1e-14));
  REQUIRE_INVALID(update(stats, Matrix<double>::Zero(3, 1)), "update (RunningMeanStd)", "batch must have 2 rows");
  REQUIRE_INVALID(make_running_mean_std(0), "make_running_mean_std", "features must be >= 1");
}

TEST_CASE("reward scaling divides by the std of the running discounted return", "[rl][running-stats]") {
  RewardScaler scaler = make_reward_scaler(2, 0.5);
  RunningMeanStd reference = make_running_mean_std(1);
  Vector<double> g = Vector<double>::Zero(2);
  const std::vector<bool> none{false, false}, first_ends{true, false};
  for (int t = 0; t < 6; ++t) {
    Vector<double> rewards(2);
    rewards << 1.0 + t, -2.0 * t;
    g = 0.5 * g + rewards;
    update(reference, g.transpose());
    const std::vector<bool>& ended = t == 2 ? first_ends : none;
    Vector<double> scaled = rewards;
    scale_rewards(scaler, scaled, ended);
    CHECK((scaled - rewards / std::sqrt(reference.variance[0] + 1e-8)).norm() <= 1e-12);
    if (ended[0]) g[0] = 0;
  }
  Vector<double> wrong(3);
  REQUIRE_INVALID(scale_rewards(scaler, wrong, none), "scale_rewards", "rewards must have 2 entries");
}
