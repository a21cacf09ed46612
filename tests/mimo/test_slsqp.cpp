#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>
#include <kspin/mimo/slsqp.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("SLSQP is feasible and improves on its MMSE start", "[mimo][slsqp]") {
  std::mt19937_64 rng(41);
  for (double snr : {10.0, 20.0}) {
    const LinkBudget budget = LinkBudget::from_snr_db(snr);
    const ComplexMatrix s = random_channel(4, 4, rng);
    const SlsqpResult result = slsqp_beamformer(s, budget);
    CHECK(transmit_power(result.beamformer) <= budget.power);
    CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)).epsilon(1e-12));
    CHECK(result.sum_rate > sum_rate(s, mmse_beamformer(s, budget)) + 0.1);
    CHECK(result.evaluations >= 2);
  }
}

TEST_CASE("SLSQP validates its parameters", "[mimo][slsqp][errors]") {
  SlsqpParameters parameters;
  parameters.max_evaluations = 0;
  REQUIRE_INVALID(parameters.validate(), "SlsqpParameters", "max_evaluations");
  parameters = {};
  parameters.max_seconds = -1.0;
  std::mt19937_64 rng(1);
  REQUIRE_INVALID(slsqp_beamformer(random_channel(2, 2, rng), LinkBudget{}, parameters), "max_seconds");
}
