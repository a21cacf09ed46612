#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("solve mode is feasible and never below its WMMSE start", "[mimo][kspin_solve]") {
  std::mt19937_64 rng(31);
  KSpinSolveParameters parameters;
  parameters.iterations = 100;
  int improved = 0;
  for (double snr : {10.0, 20.0}) {
    const LinkBudget budget = LinkBudget::from_snr_db(snr);
    for (int c = 0; c < 3; ++c) {
      const ComplexMatrix s = random_channel(4, 4, rng);
      const KSpinSolveResult result = kspin_solve(s, budget, parameters);
      CHECK(transmit_power(result.beamformer) <= budget.power);
      CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)).epsilon(1e-12));
      CHECK(result.sum_rate >= result.wmmse_sum_rate);
      CHECK(result.wmmse_sum_rate == Approx(wmmse(s, budget, parameters.wmmse, mmse_beamformer(s, budget)).sum_rate));
      if (result.sum_rate > result.wmmse_sum_rate * (1.0 + 1e-4)) ++improved;
    }
  }
  CHECK(improved >= 3);  // the Adam phase really improves on WMMSE's stopping point
}

TEST_CASE("solve mode is reproducible and validates its parameters", "[mimo][kspin_solve][errors]") {
  std::mt19937_64 rng(2);
  const ComplexMatrix s = random_channel(3, 3, rng);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  KSpinSolveParameters parameters;
  parameters.iterations = 20;
  CHECK(kspin_solve(s, budget, parameters).beamformer == kspin_solve(s, budget, parameters).beamformer);
  parameters.learning_rate = 0.0;
  REQUIRE_INVALID(kspin_solve(s, budget, parameters), "KSpinSolveParameters", "learning_rate");
  parameters = {};
  parameters.random_starts = -1;
  REQUIRE_INVALID(parameters.validate(), "random_starts");
  REQUIRE_INVALID(kspin_solve(s, LinkBudget{std::nan(""), 1.0}), "LinkBudget", "power");
}
