// Fuzz targets of kspin/maxcut/: graphs (Gset, edge lists), partitions, the four QUBO formats and
// 0/1 solutions. See targets.hpp.
#include "targets.hpp"

#include <kspin/maxcut/maxcut.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace kspin::fuzz {
namespace {

namespace mc = kspin::maxcut;

std::istringstream stream_of(std::string_view bytes) { return std::istringstream(std::string(bytes)); }

void graph_round_trip(std::string_view bytes, const mc::GraphReadOptions& options) {
  std::istringstream in = stream_of(bytes);
  const mc::Graph graph = mc::parse_graph(in, "fuzz", options);
  const mc::Graph back = own_output([&] {
    std::ostringstream out;
    mc::write_gset(out, graph);
    std::istringstream again(out.str());
    return mc::parse_graph(again, "round trip");
  });
  KSPIN_FUZZ_CHECK(back.vertex_count == graph.vertex_count);
  KSPIN_FUZZ_CHECK(back.edges.size() == graph.edges.size());
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    KSPIN_FUZZ_CHECK(back.edges[e].u == graph.edges[e].u && back.edges[e].v == graph.edges[e].v);
    KSPIN_FUZZ_CHECK(back.edges[e].weight == graph.edges[e].weight);
  }
}

void gset(std::string_view bytes) { graph_round_trip(bytes, {}); }

void edge_list(std::string_view bytes) {
  mc::GraphReadOptions options;
  options.format = mc::GraphFormat::edge_list;
  options.index_base = 0;
  graph_round_trip(bytes, options);
}

void partition(std::string_view bytes) {
  std::istringstream in = stream_of(bytes);
  const mc::Spins spins = mc::parse_partition(in, "fuzz", 16);
  KSPIN_FUZZ_CHECK(own_output([&] {
                     std::ostringstream out;
                     mc::write_partition(out, spins);
                     std::istringstream again(out.str());
                     return mc::parse_partition(again, "round trip", 16);
                   }) == spins);
}

// The problem's terms without zeros, each pair as (min, max), sorted: what a writer keeps.
std::vector<mc::QuboCoupling> normalized(const mc::Qubo& qubo) {
  std::vector<mc::QuboCoupling> couplings;
  for (mc::QuboCoupling c : qubo.couplings) {
    if (c.weight == 0) continue;
    if (c.i > c.j) std::swap(c.i, c.j);
    couplings.push_back(c);
  }
  std::sort(couplings.begin(), couplings.end(),
            [](const mc::QuboCoupling& a, const mc::QuboCoupling& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return couplings;
}

void qubo_round_trip(std::string_view bytes, mc::QuboFormat format) {
  std::istringstream in = stream_of(bytes);
  const mc::Qubo qubo = mc::parse_qubo(in, "fuzz", mc::QuboReadOptions{format, 1});
  KSPIN_FUZZ_CHECK(qubo.sense == mc::default_sense(format));
  // The reduction to Max-Cut agrees with the objective where both are exact: integral problems
  // with small coefficients.
  bool small = mc::is_integral(qubo) && qubo.variable_count <= 2000;
  for (const double a : qubo.linear) small = small && std::abs(a) < 1e6;
  for (const mc::QuboCoupling& c : qubo.couplings) small = small && std::abs(c.weight) < 1e6;
  if (small) {
    const mc::QuboMaxCut reduction = mc::qubo_to_max_cut(qubo);
    for (int pattern = 0; pattern < 3; ++pattern) {
      mc::Assignment x(static_cast<std::size_t>(qubo.variable_count));
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = pattern == 0 ? 0 : pattern == 1 ? 1 : (i % 2 == 0);
      const double cut = mc::cut_value(reduction.graph, mc::spins_from_assignment(x));
      KSPIN_FUZZ_CHECK(reduction.objective_of_cut(cut) == mc::qubo_objective(qubo, x));
    }
  }
  if (qubo.offset != 0) return;  // the formats have no constant term: write_qubo refuses it
  const mc::Qubo back = own_output([&] {
    std::ostringstream out;
    mc::write_qubo(out, qubo, format);
    std::istringstream again(out.str());
    return mc::parse_qubo(again, "round trip", mc::QuboReadOptions{format, 1});
  });
  KSPIN_FUZZ_CHECK(back.variable_count == qubo.variable_count);
  KSPIN_FUZZ_CHECK(back.linear == qubo.linear);
  const std::vector<mc::QuboCoupling> before = normalized(qubo), after = normalized(back);
  KSPIN_FUZZ_CHECK(before.size() == after.size());
  for (std::size_t c = 0; c < before.size(); ++c)
    KSPIN_FUZZ_CHECK(before[c].i == after[c].i && before[c].j == after[c].j && before[c].weight == after[c].weight);
}

void qubo_orlib(std::string_view bytes) { qubo_round_trip(bytes, mc::QuboFormat::orlib); }
void qubo_mqlib(std::string_view bytes) { qubo_round_trip(bytes, mc::QuboFormat::mqlib); }
void qubo_qbsolv(std::string_view bytes) { qubo_round_trip(bytes, mc::QuboFormat::qbsolv); }
void qubo_coo(std::string_view bytes) { qubo_round_trip(bytes, mc::QuboFormat::coo); }

void assignment(std::string_view bytes) {
  std::istringstream in = stream_of(bytes);
  const mc::Assignment x = mc::parse_assignment(in, "fuzz", 16);
  std::string text;
  for (const std::uint8_t v : x) text += v ? "1\n" : "0\n";
  KSPIN_FUZZ_CHECK(own_output([&] {
                     std::istringstream again(text);
                     return mc::parse_assignment(again, "round trip", 16);
                   }) == x);
}

}  // namespace

void add_maxcut_targets(std::vector<NamedTarget>& targets) {
  targets.insert(targets.end(), {{"gset", gset},
                                 {"edge_list", edge_list},
                                 {"partition", partition},
                                 {"qubo_orlib", qubo_orlib},
                                 {"qubo_mqlib", qubo_mqlib},
                                 {"qubo_qbsolv", qubo_qbsolv},
                                 {"qubo_coo", qubo_coo},
                                 {"assignment", assignment}});
}

}  // namespace kspin::fuzz
