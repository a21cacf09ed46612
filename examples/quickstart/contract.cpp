// Contracting a network within a memory or parallelism target in two calls: a sliced plan
// (find_plan) and the executor (contract), which sums the slices over threads.
#include <kspin/tnco/executor.hpp>
#include <kspin/tnco/find_path.hpp>
#include <kspin/tnco/formats.hpp>

#include <iostream>
#include <vector>

void contract_in_slices() {
  namespace tn = kspin::tnco;
  // trace(M M M M) of the 3x3 all-ones matrix M: M^4 = 27 M, so the trace is 81. At least 3
  // slices, so that 3 threads (or MPI ranks) can share the work.
  const tn::Network network = tn::parse_einsum("ab,bc,cd,da->", {{3, 3}, {3, 3}, {3, 3}, {3, 3}});
  tn::SliceTarget target;
  target.min_slices = 3;  // or target.max_log2_width = W: at most 2^W elements per intermediate
  const tn::PlanResult plan = tn::find_plan(network, tn::Method::automatic, kspin::Budget{.seed = 1}, target, {},
                                            tn::Objective::flops);
  const std::vector<std::vector<double>> matrices(4, std::vector<double>(9, 1.0));  // row-major
  const tn::ContractionResult<double> result = tn::contract(network, matrices, plan.plan, tn::ExecutorParameters{.threads = 3});
  std::cout << "contract: " << result.values[0] << " in " << result.slices_done << " slices\n";
}
