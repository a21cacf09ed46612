// QUBO in one call: the best x in {0,1}^n of f(x) = sum_i a_i x_i + sum_{i<j} w_ij x_i x_j, in either
// sense, solved as the Max-Cut it reduces to exactly (one more vertex).
#include <kspin/maxcut/maxcut.hpp>

#include <iostream>

void solve_a_qubo() {
  namespace mc = kspin::maxcut;
  // The heaviest set of items on a 6-cycle with no two neighbours: a_i is item i's value, w = -10
  // penalizes taking both ends of an edge. (A file: mc::read_qubo("bqp50_1.qubo").)
  mc::Qubo qubo;
  qubo.variable_count = 6;
  qubo.linear = {3, 2, 4, 1, 5, 2};
  for (kspin::Index i = 0; i < 6; ++i) qubo.couplings.push_back({i, (i + 1) % 6, -10.0});
  qubo.sense = mc::Sense::maximize;
  const mc::QuboResult result = mc::solve_qubo(qubo, kspin::Budget{.time_limit_s = 0.2, .seed = 1});
  std::cout << "qubo: f = " << result.objective << ", x =";
  for (const std::uint8_t x : result.x) std::cout << ' ' << int{x};
  std::cout << '\n';
}
