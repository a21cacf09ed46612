// Massive-MIMO beamforming (App. F): K-spin replicas started from WMMSE and MMSE, on one channel.
#include <kspin/mimo/mimo.hpp>

#include <iostream>

void beamform_one_channel() {
  namespace mimo = kspin::mimo;
  kspin::Rng rng(1);
  const mimo::ComplexMatrix channel = mimo::random_channel(/*antennas=*/8, /*users=*/4, rng);
  const mimo::LinkBudget budget = mimo::LinkBudget::from_snr_db(10);
  const mimo::KSpinSolveResult result = mimo::kspin_solve(channel, budget);
  std::cout << "mimo: sum-rate " << result.sum_rate << " bit/s/Hz (WMMSE alone " << result.wmmse_sum_rate << ")\n";
}
