#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("solve mode: the Adam replicas themselves climb from their starts", "[mimo][kspin_solve]") {
  Rng rng(31);
  KSpinSolveParameters parameters;
  parameters.iterations = 100;
  int beats_wmmse = 0, wmmse_replica_up = 0, mmse_replica_up = 0, random_replicas_up = 0, random_replicas = 0;
  for (double snr : {10.0, 20.0}) {
    const LinkBudget budget = LinkBudget::from_snr_db(snr);
    for (int c = 0; c < 10; ++c) {
      const ComplexMatrix s = random_channel(4, 4, rng);
      const KSpinSolveResult result = kspin_solve(s, budget, parameters);
      CHECK(result.status == Status::completed);
      CHECK(result.iterations == 100);
      CHECK(transmit_power(result.beamformer) <= budget.power);
      CHECK(result.sum_rate == Approx(sum_rate(s, result.beamformer)).epsilon(1e-12));
      CHECK(result.wmmse_sum_rate == Approx(wmmse(s, budget, parameters.wmmse, mmse_beamformer(s, budget)).sum_rate));
      REQUIRE(result.start_sum_rates.size() == 4);
      REQUIRE(result.final_sum_rates.size() == 4);
      // Each replica's last Adam iterate against its own start (no keep-best involved).
      if (result.final_sum_rates[0] > result.start_sum_rates[0]) ++wmmse_replica_up;
      if (result.final_sum_rates[1] > result.start_sum_rates[1]) ++mmse_replica_up;
      for (Index k = 2; k < 4; ++k) {
        ++random_replicas;
        if (result.final_sum_rates[k] > result.start_sum_rates[k] + 1.0) ++random_replicas_up;
      }
      if (result.sum_rate > result.wmmse_sum_rate * (1.0 + 1e-4)) ++beats_wmmse;
    }
  }
  // Measured on these 20 channels (4 x 4, 10 and 20 dB, 100 Adam iterations): the WMMSE replica
  // ends above its start on 20/20, the MMSE replica on 20/20, every random replica (40/40) gains
  // > 3.9 bit/s/Hz, and the result beats WMMSE by > 0.01 % on 16/20. The test asks 15, 15, 36, 10.
  CHECK(wmmse_replica_up >= 15);
  CHECK(mmse_replica_up >= 15);
  CHECK(random_replicas_up >= 36);
  CHECK(beats_wmmse >= 10);
}

TEST_CASE("solve mode is reproducible and validates its parameters", "[mimo][kspin_solve][errors]") {
  Rng rng(2);
  const ComplexMatrix s = random_channel(3, 3, rng);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  KSpinSolveParameters parameters;
  parameters.iterations = 20;
  CHECK(kspin_solve(s, budget, parameters).beamformer == kspin_solve(s, budget, parameters).beamformer);
  parameters.iterations = 0;  // the starts only: nothing to run
  const KSpinSolveResult starts = kspin_solve(s, budget, parameters);
  CHECK(starts.status == Status::completed);
  CHECK(starts.iterations == 0);
  CHECK(starts.final_sum_rates == starts.start_sum_rates);
  parameters.iterations = 20;
  parameters.learning_rate = 0.0;
  REQUIRE_INVALID(kspin_solve(s, budget, parameters), "KSpinSolveParameters", "learning_rate");
  parameters = {};
  parameters.random_starts = -1;
  REQUIRE_INVALID(parameters.validate(), "random_starts");
  REQUIRE_INVALID(kspin_solve(s, LinkBudget{std::nan(""), 1.0}), "LinkBudget", "power");
}
