// Tests for kspin/maxcut/graph_io.hpp: the Gset and edge-list readers, every error case, and a
// mutated corpus that must parse or fail cleanly.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace kspin;
using namespace kspin::maxcut;

namespace {
Graph parse(const std::string& text, GraphReadOptions options = {}) {
  std::istringstream in(text);
  return parse_graph(in, "g.txt", options);
}
GraphReadOptions edge_list(int base, Index vertex_count = 0) {
  GraphReadOptions options;
  options.format = GraphFormat::edge_list;
  options.index_base = base;
  options.vertex_count = vertex_count;
  return options;
}
}  // namespace

TEST_CASE("a Gset file is read with 1-based ids and isolated vertices kept", "[maxcut][graph_io]") {
  const Graph graph = parse("5 3\n1 2 1\n2 3 -1\n\n4 1 2.5\n");
  CHECK(graph.vertex_count == 5);  // vertex 5 has no edge
  REQUIRE(graph.edges.size() == 3);
  CHECK(graph.edges[0].u == 0);
  CHECK(graph.edges[0].v == 1);
  CHECK(graph.edges[1].weight == -1.0);
  CHECK(graph.edges[2].u == 3);
  CHECK(graph.edges[2].v == 0);
  CHECK(graph.edges[2].weight == 2.5);
  CHECK(parse("3 0\n").edges.empty());
  CHECK(parse("2 1 \r\n1 2 1\r\n").edges.size() == 1);  // CRLF and trailing blanks
}

TEST_CASE("edge lists take 0- or 1-based ids, optional weights and comments", "[maxcut][graph_io]") {
  const Graph zero = parse("# a comment\n0 1\n1 2 -2 % trailing comment\n\n", edge_list(0));
  CHECK(zero.vertex_count == 3);
  REQUIRE(zero.edges.size() == 2);
  CHECK(zero.edges[0].weight == 1.0);
  CHECK(zero.edges[1].weight == -2.0);
  const Graph one = parse("1 2\n2 3 0.5\n", edge_list(1));
  CHECK(one.vertex_count == 3);
  CHECK(one.edges[1].u == 1);
  // A vertex count larger than the largest id keeps the isolated vertices.
  CHECK(parse("1 2\n", edge_list(1, 6)).vertex_count == 6);
  REQUIRE_INVALID(parse("1 7\n", edge_list(1, 6)), "g.txt:1:", "vertex id 7 is outside [1, 6]");
  REQUIRE_INVALID(parse("0 1\n", edge_list(1)), "g.txt:1:", "vertex id 0 is outside [1, ");
  REQUIRE_INVALID(parse("# nothing\n", edge_list(0)), "g.txt", "the graph is empty");
  REQUIRE_INVALID(parse("0 1 1 1\n", edge_list(0)), "g.txt:1:", "found 4 tokens");
  REQUIRE_INVALID(parse("0 1\n", edge_list(2)), "GraphReadOptions", "index_base must be 0 or 1");
}

TEST_CASE("every malformed Gset input names the file and line", "[maxcut][graph_io]") {
  REQUIRE_INVALID(parse(""), "g.txt", "empty file");
  REQUIRE_INVALID(parse("\n\n"), "g.txt", "empty file");
  REQUIRE_INVALID(parse("5\n"), "g.txt:1:", "header must be \"n m\"");
  REQUIRE_INVALID(parse("5 3 1\n"), "g.txt:1:", "header must be \"n m\"");
  REQUIRE_INVALID(parse("five 3\n"), "g.txt:1:", "vertex count n must be an integer", "'five'");
  REQUIRE_INVALID(parse("0 0\n"), "g.txt:1:", "vertex count n");
  REQUIRE_INVALID(parse("-4 1\n"), "g.txt:1:", "vertex count n");
  REQUIRE_INVALID(parse("99999999999999999999 1\n"), "g.txt:1:", "vertex count n");
  REQUIRE_INVALID(parse("4 x\n"), "g.txt:1:", "edge count m");
  REQUIRE_INVALID(parse("3 4\n"), "g.txt:1:", "m = 4 edges cannot fit", "n = 3");
  REQUIRE_INVALID(parse("4 2\n1 2 1\n"), "g.txt:2:", "ends after 1 of the m = 2 edges");
  REQUIRE_INVALID(parse("4 1\n1 2 1\n2 3 1\n"), "g.txt:3:", "more edge lines than the m = 1");
  REQUIRE_INVALID(parse("4 1\n1 2\n"), "g.txt:2:", "must be \"i j w\"");
  REQUIRE_INVALID(parse("4 1\n1 2 1 9\n"), "g.txt:2:", "found 4 tokens");
  REQUIRE_INVALID(parse("4 1\n1 b 1\n"), "g.txt:2:", "vertex id 'b' is not an integer");
  REQUIRE_INVALID(parse("4 1\n1 2.5 1\n"), "g.txt:2:", "vertex id '2.5' is not an integer");
  REQUIRE_INVALID(parse("4 1\n1 5 1\n"), "g.txt:2:", "vertex id 5 is outside [1, 4]");
  REQUIRE_INVALID(parse("4 1\n0 2 1\n"), "g.txt:2:", "vertex id 0 is outside [1, 4]");
  REQUIRE_INVALID(parse("4 1\n3 3 1\n"), "g.txt:2:", "self-loop on vertex 3");
  REQUIRE_INVALID(parse("4 1\n1 2 w\n"), "g.txt:2:", "weight 'w' is not a finite number");
  REQUIRE_INVALID(parse("4 1\n1 2 nan\n"), "g.txt:2:", "not a finite number");
  REQUIRE_INVALID(parse("4 1\n1 2 inf\n"), "g.txt:2:", "not a finite number");
  REQUIRE_INVALID(parse("4 1\n1 2 1e999\n"), "g.txt:2:", "not a finite number");
  REQUIRE_INVALID(parse("4 3\n1 2 1\n3 4 1\n2 1 1\n"), "g.txt:4:", "duplicate edge", "line 2");
}

TEST_CASE("a file that cannot be opened, read or written is an I/O failure, not bad input", "[maxcut][graph_io]") {
  REQUIRE_RUNTIME_ERROR(read_graph("/nonexistent/G0.txt"), "kspin: /nonexistent/G0.txt: cannot open");
  REQUIRE_RUNTIME_ERROR(read_partition("/nonexistent/p.txt", 3), "kspin: /nonexistent/p.txt: cannot open");
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "kspin-maxcut-test-graph-io";
  std::filesystem::create_directories(folder);
  REQUIRE_RUNTIME_ERROR(read_graph(folder.string()), "cannot open", "it is a directory");
  // Malformed content read from a file stays bad input, located by file and line.
  const std::string malformed = (folder / "malformed.txt").string();
  {
    std::ofstream out(malformed);
    out << "3 1\n1 x 1\n";
  }
  REQUIRE_INVALID(read_graph(malformed), malformed + ":2:", "vertex id 'x' is not an integer");
  // write_partition_file and read_partition round-trip; a wrong size is bad input.
  const std::string partition = (folder / "p.partition").string();
  write_partition_file(partition, Spins{1, -1, -1});
  CHECK(read_partition(partition, 3) == Spins{1, -1, -1});
  REQUIRE_INVALID(read_partition(partition, 4), partition, "has 3 spins, the graph has 4 vertices");
  const std::string unwritable = (folder / "no-such-folder" / "p.partition").string();
  REQUIRE_RUNTIME_ERROR(write_partition_file(unwritable, Spins{1}), unwritable, "cannot open the file for writing");
  if (std::filesystem::exists("/dev/full"))  // every write fails with ENOSPC
    REQUIRE_RUNTIME_ERROR(write_partition_file("/dev/full", Spins(4096, 1)), "/dev/full", "write error");
  std::filesystem::remove_all(folder);
}

TEST_CASE("write_gset and parse_graph round-trip", "[maxcut][graph_io]") {
  const Graph graph = testing::random_graph(12, 0.4, 3, testing::Weights::reals);
  std::ostringstream out;
  write_gset(out, graph);
  const Graph back = parse(out.str());
  REQUIRE(back.vertex_count == graph.vertex_count);
  REQUIRE(back.edges.size() == graph.edges.size());
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    CHECK(back.edges[e].u == graph.edges[e].u);
    CHECK(back.edges[e].v == graph.edges[e].v);
    CHECK(back.edges[e].weight == graph.edges[e].weight);
  }
}

TEST_CASE("a mutated corpus parses to a valid graph or fails with a located message", "[maxcut][graph_io]") {
  // Seeds: a valid Gset file and a valid edge list. Each mutant changes a few bytes, deletes or
  // repeats a span, or cuts the file short; it must either parse into a graph that passes the
  // full validation, or throw std::invalid_argument that names the source. Anything else (another
  // exception type, a crash, a hang, a sanitizer report in CI) fails.
  std::ostringstream gset;
  write_gset(gset, testing::random_graph(9, 0.5, 11, testing::Weights::small_integers));
  const std::string seeds[] = {gset.str(), "0 1 1\n1 2 -1\n# c\n2 3\n3 0 0.5\n"};
  const char alphabet[] = "0123456789 -+.\n\t#%eEnaix\r";
  Rng rng(2024);
  int parsed = 0, rejected = 0;
  for (int mutant = 0; mutant < 4000; ++mutant) {
    const int which = mutant % 2;
    std::string text = seeds[which];
    const int edits = 1 + static_cast<int>(rng.uniform_index(4));
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng.uniform_index(text.size());
      switch (rng.uniform_index(5)) {
        case 0: text[at] = alphabet[rng.uniform_index(sizeof alphabet - 1)]; break;
        case 1: text.erase(at, 1 + rng.uniform_index(6)); break;
        case 2: text.insert(at, 1, alphabet[rng.uniform_index(sizeof alphabet - 1)]); break;
        case 3: text.insert(at, text.substr(at, rng.uniform_index(12))); break;
        default: text.resize(at); break;
      }
    }
    std::istringstream in(text);
    try {
      const Graph graph = parse_graph(in, "mutant.txt", which == 0 ? GraphReadOptions{} : edge_list(0));
      const Adjacency adjacency = make_adjacency(graph);  // throws if the graph were invalid
      CHECK(adjacency.vertex_count == graph.vertex_count);
      ++parsed;
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      if (message.rfind("kspin: mutant.txt", 0) != 0) FAIL("unlocated message: " << message << "\nfor input:\n" << text);
      ++rejected;
    }
  }
  CHECK(parsed > 100);    // the corpus exercises both outcomes
  CHECK(rejected > 1000);
}

TEST_CASE("partition files hold one spin per vertex", "[maxcut][graph_io]") {
  const Spins spins{1, -1, -1, 1};
  std::ostringstream out;
  write_partition(out, spins);
  std::istringstream in(out.str());
  CHECK(parse_partition(in, "p.txt", 4) == spins);
  std::istringstream spaced("1 -1 # comment\n+1\n-1\n");
  CHECK(parse_partition(spaced, "p.txt", 4) == Spins{1, -1, 1, -1});
  const auto parse_spins = [](const std::string& text, Index n) {
    std::istringstream s(text);
    return parse_partition(s, "p.txt", n);
  };
  REQUIRE_INVALID(parse_spins("1\n0\n", 2), "p.txt:2:", "a spin must be -1 or +1, got '0'");
  REQUIRE_INVALID(parse_spins("1\n2\n", 2), "p.txt:2:", "got '2'");
  REQUIRE_INVALID(parse_spins("1\nx\n", 2), "p.txt:2:", "got 'x'");
  REQUIRE_INVALID(parse_spins("1\n-1\n1\n", 2), "p.txt:3:", "more than the 2 vertices of the graph");
  REQUIRE_INVALID(parse_spins("1\n", 2), "p.txt", "has 1 spins, the graph has 2 vertices");
}
