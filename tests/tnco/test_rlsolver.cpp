// Tests for kspin/tnco/rlsolver.hpp: adjacency lists to a closed network of bonds and back, and
// malformed lists refused with their line.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/rlsolver.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("RLSolver lists: adjacency to a closed network of bonds, and back", "[tnco][formats][rlsolver]") {
  const std::string triangle_and_tail = "[[1, 2], [2, 0, 3], [0, 1], [1]]\n";
  const Network network = parse_rlsolver(triangle_and_tail);
  CHECK(network.tensors == std::vector<std::vector<Index>>{{0, 1}, {2, 0, 3}, {1, 2}, {3}});
  CHECK(network.dimensions == std::vector<std::int64_t>{2, 2, 2, 2});
  CHECK(network.output.empty());
  CHECK(format_rlsolver(network) == triangle_and_tail);
  CHECK(parse_rlsolver("[(1,), (0,)]", "l", 3).dimensions == std::vector<std::int64_t>{3});
  CHECK(parse_rlsolver("# a comment\n[[1],\n [0],\n []]").tensors.size() == 3);  // a tensor without bonds

  Rng rng(8);  // a random simple graph survives write -> read
  const Network random = test::random_network(rng, 50, 40, 2, 0);
  Network uniform = random;
  std::fill(uniform.dimensions.begin(), uniform.dimensions.end(), 2);
  const Network back = parse_rlsolver(format_rlsolver(uniform));
  CHECK(format_rlsolver(back) == format_rlsolver(uniform));
  CHECK(back.index_count() == uniform.index_count());

  REQUIRE_INVALID(parse_rlsolver("[[1], [0]]", "l", 0), "bond_dimension must be >= 1");
  REQUIRE_INVALID(parse_rlsolver("[[1, 2],\n [0],\n [1]]", "n53.txt"), "n53.txt:1:",
                  "row 0 lists tensor 2 but row 2 does not list 0 (the adjacency must be symmetric)");
  REQUIRE_INVALID(parse_rlsolver("[[1], [0, 1]]", "l"), "l:1:", "row 1 lists itself (a self-loop)");
  REQUIRE_INVALID(parse_rlsolver("[[1, 1], [0]]", "l"), "row 0 lists tensor 1 twice");
  REQUIRE_INVALID(parse_rlsolver("[[1],\n [0, 2]]", "l"), "l:2:", "row 1 lists tensor 2, outside [0, 2)");
  REQUIRE_INVALID(parse_rlsolver("[[1], [-1]]", "l"), "row 1 lists tensor -1");
  REQUIRE_INVALID(parse_rlsolver("[[1], [0]", "l"), "missing ']'");
  REQUIRE_INVALID(parse_rlsolver("[[1], [0, x]]", "l"), "expected an integer or a list, found 'x'");
  REQUIRE_INVALID(parse_rlsolver("[[1], [[0]]]", "l"), "row 1 holds a nested list");
  REQUIRE_INVALID(parse_rlsolver("[[1], 0]", "l"), "row 1 must be a list of ids");
  REQUIRE_INVALID(parse_rlsolver("[]", "l"), "the list is empty");
  REQUIRE_INVALID(parse_rlsolver("5", "l"), "expected a list of lists");
  REQUIRE_INVALID(parse_rlsolver("", "l"), "the text ends where a number or a list was expected");

  Network open = network;
  open.output = {0};
  REQUIRE_INVALID(format_rlsolver(open), "format_rlsolver", "has outputs");
  REQUIRE_INVALID(format_rlsolver(parse_einsum("ab,bc,b,ac->\n2 2\n2 2\n2\n2 2")), "index 1 is on 3 tensors");
  REQUIRE_INVALID(format_rlsolver(parse_einsum("ab,ab->\n2 2\n2 2")), "share two indices");
  REQUIRE_INVALID(format_rlsolver(parse_einsum("ab,bc,ca->\n2 3\n3 2\n2 2")), "the format carries one dimension");

  const test::ScratchFile file("adjacency.txt");
  write_rlsolver_file(file.path, network);
  CHECK(read_rlsolver_file(file.path, 4).dimensions == std::vector<std::int64_t>{4, 4, 4, 4});
  REQUIRE_RUNTIME_ERROR(read_rlsolver_file("/nonexistent/kspin/l.txt"), "cannot open the file for reading");
}
