#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("WMMSE never lowers the sum-rate and never exceeds the budget", "[mimo][wmmse]") {
  Rng rng(21);
  WmmseParameters parameters;
  parameters.record_history = true;
  parameters.tolerance = 0.0;
  parameters.max_iterations = 60;
  for (auto [n, m, snr] : {std::tuple<Index, Index, double>{4, 4, 10.0}, {4, 4, 20.0}, {8, 3, 10.0}, {3, 5, 20.0}}) {
    const LinkBudget budget = LinkBudget::from_snr_db(snr);
    const ComplexMatrix s = random_channel(n, m, rng);
    const WmmseResult result = wmmse(s, budget, parameters, random_beamformer(n, m, budget.power, rng));
    REQUIRE(result.history.size() == 61);
    CHECK(result.status == Status::iteration_limit);  // tolerance 0: no convergence test passes
    CHECK(result.iterations == 60);
    for (std::size_t i = 1; i < result.history.size(); ++i) {
      CHECK(result.history[i] >= result.history[i - 1] - 1e-9 * result.history[i - 1]);
    }
    CHECK(result.history.back() > result.history.front());
    CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)));
    CHECK(transmit_power(result.beamformer) <= budget.power);
    // Every iterate is feasible: rerun with every iteration limit.
    for (Index limit = 1; limit <= 5; ++limit) {
      WmmseParameters short_run;
      short_run.max_iterations = limit;
      short_run.tolerance = 0.0;
      CHECK(transmit_power(wmmse(s, budget, short_run).beamformer) <= budget.power);
    }
  }
}

TEST_CASE("WMMSE bisection makes the power constraint bind", "[mimo][wmmse]") {
  Rng rng(5);
  const LinkBudget budget = LinkBudget::from_snr_db(20.0);
  const ComplexMatrix s = random_channel(4, 4, rng);
  const WmmseResult result = wmmse(s, budget);
  CHECK(result.status == Status::converged);
  CHECK(transmit_power(result.beamformer) == Approx(budget.power).epsilon(1e-8));
  CHECK(result.sum_rate > sum_rate(s, mmse_beamformer(s, budget)));
}

TEST_CASE("WMMSE rejects bad parameters and input", "[mimo][wmmse][errors]") {
  Rng rng(5);
  const ComplexMatrix s = random_channel(3, 3, rng);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  WmmseParameters bad;
  bad.max_iterations = 0;
  REQUIRE_INVALID(wmmse(s, budget, bad), "WmmseParameters", "max_iterations");
  bad = {};
  bad.tolerance = -1.0;
  REQUIRE_INVALID(bad.validate(), "WmmseParameters", "tolerance");
  REQUIRE_INVALID(wmmse(s, budget, {}, ComplexMatrix::Ones(2, 3)), "wmmse", "beamformer (W) must be N x M");
  REQUIRE_INVALID(wmmse(s, LinkBudget{0.0, 1.0}), "LinkBudget", "power");
}
