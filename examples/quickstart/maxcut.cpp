// Max-Cut in one call: the best cut of a graph within a budget (App. D's K-spin replicas, then
// local search and Breakout Local Search).
#include <kspin/maxcut/maxcut.hpp>

#include <iostream>

void solve_a_max_cut() {
  namespace mc = kspin::maxcut;
  // The Petersen graph (a file: mc::read_graph("G14.txt"), Gset format); its maximum cut is 12.
  mc::Graph graph{10, {}};
  for (kspin::Index i = 0; i < 5; ++i) {
    graph.edges.push_back({i, (i + 1) % 5, 1.0});          // the outer cycle
    graph.edges.push_back({i, i + 5, 1.0});                // the spokes
    graph.edges.push_back({i + 5, (i + 2) % 5 + 5, 1.0});  // the inner star
  }
  const mc::MaxCutResult result = mc::solve_max_cut(graph, kspin::Budget{.time_limit_s = 0.2, .seed = 1});
  std::cout << "max-cut: cut " << result.cut << " of the Petersen graph (" << kspin::to_string(result.status) << ")\n";
}
