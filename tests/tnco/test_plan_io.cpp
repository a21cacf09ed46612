// Tests for kspin/tnco/plan_io.hpp: plans written and read back in both path forms with
// cotengra's index names (and "i<id>" where the network has none), through a file, and every
// malformed plan refused with its line.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/cotengra_json.hpp"
#include "kspin/tnco/plan_io.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace kspin;
using namespace kspin::tnco;

namespace {
// A ring of four matrices with cotengra's names, output "x" on the first.
const char* const ring_json = R"({"inputs": [["x", "ab", "cd"], ["cd", "e"], ["e", "f"], ["f", "ab"]],
 "output": ["x"], "size_dict": {"x": 2, "ab": 3, "cd": 2, "e": 4, "f": 2}})";
}  // namespace

TEST_CASE("plans round-trip through JSON with the network's index names", "[tnco][plan_io]") {
  const Network network = parse_cotengra_json(ring_json, "ring.json");
  // SSA: (0 1) -> 4, (2 3) -> 5, (4 5) -> 6; cotengra's "cd" and "e" sliced.
  const SlicedPlan plan{SsaPath{{{0, 1}, {2, 3}, {4, 5}}}, {2, 3}};
  const std::string linear = format_plan_json(network, plan);
  CHECK(linear == "{\"path\": [[0, 1], [0, 1], [0, 1]], \"sliced_indices\": [\"cd\", \"e\"]}\n");
  const SlicedPlan back = parse_plan_json(linear, network, "plan.json");
  CHECK(back.path.steps == plan.path.steps);
  CHECK(back.sliced == plan.sliced);
  const std::string ssa = format_plan_json(network, plan, PathForm::ssa);
  CHECK(ssa == "{\"path\": [[0, 1], [2, 3], [4, 5]], \"sliced_indices\": [\"cd\", \"e\"]}\n");
  CHECK(parse_plan_json(ssa, network, "plan.json", PathForm::ssa).path.steps == plan.path.steps);
  // Through a file; "sliced_indices" absent means none; other keys are ignored.
  test::ScratchFile file("plan.json");
  write_plan_file(file.path, network, plan);
  CHECK(read_plan_file(file.path, network).sliced == plan.sliced);
  CHECK(parse_plan_json("{\"path\": [[0, 1], [0, 1], [0, 1]], \"note\": 1}", network).sliced.empty());
  // The output index only when allowed, both ways.
  const SlicedPlan blocks{plan.path, {0}};
  const std::string with_output = format_plan_json(network, blocks);
  CHECK(parse_plan_json(with_output, network, "p", PathForm::linear, true).sliced == blocks.sliced);
  REQUIRE_INVALID(parse_plan_json(with_output, network, "p"), "p:1: ", "sliced index \"x\" is an output index");
  // A network without names: "i<id>".
  Network plain = network;
  plain.index_names.clear();
  CHECK(format_plan_json(plain, plan) == "{\"path\": [[0, 1], [0, 1], [0, 1]], \"sliced_indices\": [\"i2\", \"i3\"]}\n");
  CHECK(looks_like_plan("# a plan\n  {\"path\": []}"));
  CHECK_FALSE(looks_like_plan("[[0, 1]]"));
  CHECK_FALSE(looks_like_plan(""));
}

TEST_CASE("malformed plans are refused with their line", "[tnco][plan_io]") {
  const Network network = parse_cotengra_json(ring_json, "ring.json");
  const auto parse = [&](const std::string& text) { return parse_plan_json(text, network, "bad.plan"); };
  REQUIRE_INVALID(parse("[[0, 1]]"), "bad.plan:1: ", "expected a JSON object");
  REQUIRE_INVALID(parse("{\"sliced_indices\": []}"), "the object has no \"path\"");
  REQUIRE_INVALID(parse("{\"path\": {}}"), "\"path\" must be an array of pairs, found an object");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1],\n [0, 1, 2], [0, 1]]}"), "bad.plan:2: ", "step 1 must be a pair");
  REQUIRE_INVALID(parse("{\"path\": [[0, -1], [0, 1], [0, 1]]}"), "a tensor of step 0 is -1, outside [0, ");
  REQUIRE_INVALID(parse("{\"path\": [[0, \"a\"], [0, 1], [0, 1]]}"), "a tensor of step 0 must be an integer");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 1]]}"), "bad.plan", "a complete path of 4 tensors has 3 steps");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 7], [0, 1]]}"), "bad.plan", "step 1 names position 7");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 1], [0, 1]],\n \"sliced_indices\": \"e\"}"), "bad.plan:2: ",
                  "\"sliced_indices\" must be an array of index names, found a string");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 1], [0, 1]], \"sliced_indices\": [\"e\",\n 3]}"), "bad.plan:2: ",
                  "holds a number where an index name (a string) was expected");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 1], [0, 1]], \"sliced_indices\": [\"zz\"]}"),
                  "sliced index \"zz\" is not an index of the network");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 1], [0, 1]], \"sliced_indices\": [\"e\", \"e\"]}"),
                  "sliced index \"e\" is named twice");
  REQUIRE_INVALID(parse("{\"path\": [[0, 1], [0, 1], [0, 1]], \"sliced_indices\": [\"e\"]"), "bad.plan:1: ");
  REQUIRE_INVALID(parse_plan_json("{\"path\": [[0, 1], [2, 2], [4, 5]]}", network, "bad.plan", PathForm::ssa), "bad.plan",
                  "step 1 names tensor 2, which an earlier step");
  REQUIRE_RUNTIME_ERROR(read_plan_file("/nonexistent/plan.json", network), "/nonexistent/plan.json");
}
