// Tests for kspin/tnco/path_io.hpp: paths as one list of pairs, written and read in both forms.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/path_io.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("paths: one list of pairs, written and read in both forms", "[tnco][formats][path]") {
  const LinearPath linear{{{0, 1}, {2, 0}, {1, 0}}};
  CHECK(format_path(linear) == "[[0, 1], [2, 0], [1, 0]]\n");
  CHECK(parse_linear_path(format_path(linear)).steps == linear.steps);
  CHECK(parse_linear_path("[(0, 1), (2, 0),\n (1, 0),]  # opt_einsum's form\n").steps == linear.steps);
  CHECK(parse_linear_path("[]").steps.empty());
  const SsaPath ssa = linear_to_ssa(4, linear);
  CHECK(parse_ssa_path(format_path(ssa), "p", 4).steps == ssa.steps);

  REQUIRE_INVALID(parse_linear_path("[[0, 1],\n [2]]", "p.json"), "p.json:2:", "step 1 has 1 entries; only pairwise");
  REQUIRE_INVALID(parse_linear_path("[[0, 1, 2]]", "p.json"), "step 0 has 3 entries");
  REQUIRE_INVALID(parse_linear_path("[[0, -1]]", "p.json"), "step 0 names tensor -1");
  REQUIRE_INVALID(parse_linear_path("[[0, [1]]]", "p.json"), "holds a nested list");
  REQUIRE_INVALID(parse_linear_path("[3]", "p.json"), "step 0 must be a pair");
  REQUIRE_INVALID(parse_linear_path("7", "p.json"), "expected a list of pairs");
  REQUIRE_INVALID(parse_linear_path("[[0, 1]", "p.json"), "p.json:1:", "missing ']'");
  REQUIRE_INVALID(parse_linear_path("[(0, 1]]", "p.json"), "expected ',' or ')'");
  REQUIRE_INVALID(parse_linear_path("[[0, 1]] [[1, 0]]", "p.json"), "after the list");
  REQUIRE_INVALID(parse_linear_path("[[0, 3]]", "p.json", 2), "p.json", "step 0 names position 3");
  REQUIRE_INVALID(parse_ssa_path("[[0, 1], [0, 2]]", "p.json", 3), "p.json", "already contracted");

  const test::ScratchFile file("path.json");
  write_path_file(file.path, linear);
  CHECK(read_linear_path_file(file.path, 4).steps == linear.steps);
  write_path_file(file.path, ssa);
  CHECK(read_ssa_path_file(file.path, 4).steps == ssa.steps);
  REQUIRE_RUNTIME_ERROR(read_ssa_path_file("/nonexistent/kspin/p.json"), "cannot open the file for reading");
  REQUIRE_RUNTIME_ERROR(write_path_file("/nonexistent/kspin/p.json", ssa), "cannot open the file for writing");
}
