#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>
#include <kspin/mimo/slsqp.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("SLSQP is feasible, converges and reaches WMMSE's sum-rate", "[mimo][slsqp]") {
  Rng rng(41);
  int above_mmse = 0;
  for (double snr : {10.0, 20.0}) {
    const LinkBudget budget = LinkBudget::from_snr_db(snr);
    for (int c = 0; c < 10; ++c) {
      const ComplexMatrix s = random_channel(4, 4, rng);
      const SlsqpResult result = slsqp_beamformer(s, budget);
      CHECK(transmit_power(result.beamformer) <= budget.power);
      CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)).epsilon(1e-12));
      CHECK(result.evaluations >= 2);
      CHECK(result.status == status_from_nlopt(result.nlopt_status));
      CHECK(result.status == Status::converged);
      CHECK(result.sum_rate >= wmmse(s, budget).sum_rate - 0.1);
      if (result.sum_rate > sum_rate(s, mmse_beamformer(s, budget)) + 0.1) ++above_mmse;
    }
  }
  // Measured on these 20 channels (4 x 4): NLopt stops with FTOL_REACHED on 20/20, SLSQP ends
  // within 0.03 bit/s/Hz of WMMSE (above it on 19/20) and 0.1 above MMSE on 15/20 (at 20 dB MMSE
  // is often near-optimal already). The test asks converged, >= WMMSE - 0.1, and 12/20.
  CHECK(above_mmse >= 12);
  // A budget of 3 evaluations runs out before SLSQP's tolerances are met.
  SlsqpParameters few;
  few.max_evaluations = 3;
  const SlsqpResult capped = slsqp_beamformer(random_channel(4, 4, rng), LinkBudget::from_snr_db(10.0), few);
  CHECK(capped.nlopt_status == NLOPT_MAXEVAL_REACHED);
  CHECK(capped.status == Status::iteration_limit);
  CHECK(capped.evaluations == 3);
}

TEST_CASE("NLopt's return codes map onto kspin::Status", "[mimo][slsqp]") {
  CHECK(status_from_nlopt(NLOPT_SUCCESS) == Status::converged);
  CHECK(status_from_nlopt(NLOPT_FTOL_REACHED) == Status::converged);
  CHECK(status_from_nlopt(NLOPT_XTOL_REACHED) == Status::converged);
  CHECK(status_from_nlopt(NLOPT_MAXEVAL_REACHED) == Status::iteration_limit);
  CHECK(status_from_nlopt(NLOPT_MAXTIME_REACHED) == Status::time_limit);
  CHECK(status_from_nlopt(NLOPT_ROUNDOFF_LIMITED) == Status::failed);
  CHECK(status_from_nlopt(NLOPT_FAILURE) == Status::failed);
}

TEST_CASE("SLSQP validates its parameters", "[mimo][slsqp][errors]") {
  SlsqpParameters parameters;
  parameters.max_evaluations = 0;
  REQUIRE_INVALID(parameters.validate(), "SlsqpParameters", "max_evaluations");
  parameters = {};
  parameters.max_seconds = -1.0;
  Rng rng(1);
  REQUIRE_INVALID(slsqp_beamformer(random_channel(2, 2, rng), LinkBudget{}, parameters), "max_seconds");
}
