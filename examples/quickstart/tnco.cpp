// Tensor-network contraction ordering (App. E) in one call: a path for an einsum expression. Every
// method (greedy, random_greedy, optimal, kspin, partition, automatic) is at least as good as greedy.
#include <kspin/tnco/find_path.hpp>
#include <kspin/tnco/formats.hpp>

#include <iostream>

void find_a_contraction_path() {
  namespace tn = kspin::tnco;
  // A (2x3) B (3x4) C (4x5) -> the 2x5 product. (A B) first costs F = 2*3*4 + 2*4*5 = 64
  // multiply-adds, (B C) first 3*4*5 + 2*3*5 = 90.
  const tn::Network network = tn::parse_einsum("ab,bc,cd->ad", {{2, 3}, {3, 4}, {4, 5}});
  const tn::SearchResult result = tn::find_path(network, tn::Method::automatic, kspin::Budget{.seed = 1});
  std::cout << "tnco: " << tn::to_string(result.method) << ", F = " << result.cost.flops.to_double()
            << ", opt_einsum path " << tn::format_path(tn::ssa_to_linear(network.tensor_count(), result.path));  // ends in \n
}
