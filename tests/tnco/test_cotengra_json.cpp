// Tests for kspin/tnco/cotengra_json.hpp and the JSON reader under it (json_value.hpp): the
// Sycamore layout, strings and escapes, the writer's round trip, and every malformed input with
// its line.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/cotengra_json.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("cotengra JSON: reading the Sycamore layout, strings, escapes and the writer", "[tnco][formats][json]") {
  const std::string text = R"({
  "inputs": [
    ["a", "b", "c"],
    ["c", "d"],
    "bd\u00e9",
    ["\ud83d\ude00", "x\"y"]
  ],
  "output": ["a", "\u00e9"],
  "size_dict": {"a": 2, "b": 3, "c": 2, "d": 4, "é": 5, "😀": 2, "x\"y": 2},
  "comment": [1, 2.5e3, -0, true, false, null, {}]
})";
  const Network network = parse_cotengra_json(text);
  CHECK(network.tensors == std::vector<std::vector<Index>>{{0, 1, 2}, {2, 3}, {1, 3, 4}, {5, 6}});
  CHECK(network.dimensions == std::vector<std::int64_t>{2, 3, 2, 4, 5, 2, 2});
  CHECK(network.output == std::vector<Index>{0, 4});
  CHECK(network.index_names[4] == "\u00e9");
  CHECK(network.index_names[5] == "\U0001F600");
  CHECK(network.index_names[6] == "x\"y");

  const Network back = parse_cotengra_json(format_cotengra_json(network));
  CHECK(back.tensors == network.tensors);
  CHECK(back.dimensions == network.dimensions);
  CHECK(back.output == network.output);
  CHECK(back.index_names == network.index_names);
  CHECK(format_cotengra_json(back) == format_cotengra_json(network));

  // No output key: closed. A network without names is written with "i<id>".
  CHECK(parse_cotengra_json(R"({"inputs": [["a"], ["a"]], "size_dict": {"a": 7}})").output.empty());
  Network unnamed;
  unnamed.tensors = {{0, 1}, {1}};
  unnamed.dimensions = {2, 3};
  unnamed.output = {0};
  const std::string written = format_cotengra_json(unnamed);
  CHECK(written.find("[\"i0\", \"i1\"]") != std::string::npos);
  CHECK(parse_cotengra_json(written).tensors == unnamed.tensors);

  Rng rng(5);
  const Network random = test::random_network(rng, 30, 25, 4, 3);
  CHECK(test::same_network_by_label(random, parse_cotengra_json(format_cotengra_json(random)),
                                  [&](Index i) { return tnco::detail::label_text(random, i); }));
}

TEST_CASE("cotengra JSON: malformed input is refused with the line", "[tnco][formats][json]") {
  const auto parse = [](const std::string& text) { return parse_cotengra_json(text, "net.json"); };
  REQUIRE_INVALID(parse("{\n\"inputs\": [[\"a\"]]\n\"size_dict\": {}}"), "net.json:3:", "expected ',' or '}'");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"] [\"b\"]]}"), "net.json:1:", "expected ',' or ']'");
  REQUIRE_INVALID(parse("{\"inputs\": [], \"size_dict\": {}} x"), "after the JSON value");
  REQUIRE_INVALID(parse("{\"inputs\": [],\n \"inputs\": []}"), "net.json:2:", "repeats the key \"inputs\"");
  {  // A large object: its first 16 keys compared one by one, the others through a hash set.
    std::string inputs = "\"a\"", many;
    for (int k = 0; k < 40; ++k) {
      inputs += ", \"i" + std::to_string(k) + "\"";
      many += "\"i" + std::to_string(k) + "\": 1, ";
    }
    many = "{\"inputs\": [[" + inputs + "]], \"size_dict\": {" + many;
    CHECK(parse(many + "\"a\": 2}}").index_count() == 41);
    REQUIRE_INVALID(parse(many + "\"i3\": 2}}"), "repeats the key \"i3\"");   // met in the first 16
    REQUIRE_INVALID(parse(many + "\"i30\": 2}}"), "repeats the key \"i30\"");  // and beyond
  }
  REQUIRE_INVALID(parse("[1, 2]"), "expected a JSON object", "found an array");
  REQUIRE_INVALID(parse("{\"size_dict\": {}}"), "has no \"inputs\"");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]]}"), "has no \"size_dict\"");
  REQUIRE_INVALID(parse("{\"inputs\": {}, \"size_dict\": {}}"), "\"inputs\" must be an array");
  REQUIRE_INVALID(parse("{\"inputs\": [], \"size_dict\": {}}"), "\"inputs\" is empty");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\", 3]], \"size_dict\": {\"a\": 2}}"), "input 0 holds a number");
  REQUIRE_INVALID(parse("{\"inputs\": [7], \"size_dict\": {}}"), "input 0 must be a list of names or a string");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"\"]], \"size_dict\": {}}"), "input 0 holds an empty index name");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\", \"a\"]], \"size_dict\": {\"a\": 2}}"), "input 0 repeats index \"a\"");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"],\n[\"b\"]], \"size_dict\": {\"a\": 2}}"), "net.json:2:",
                  "index \"b\" has no entry in size_dict");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"size_dict\": {\"a\": 2,\n\"z\": 2}}"), "net.json:2:",
                  "size_dict gives a size to \"z\", which no input uses");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"size_dict\": {\"a\": 2.5}}"), "the size of \"a\" must be an integer, found 2.5");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"size_dict\": {\"a\": \"2\"}}"), "must be an integer, found a string");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"size_dict\": {\"a\": 0}}"), "the size of \"a\" is 0, outside [1,");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"size_dict\": {\"a\": 99999999999999999999}}"), "must be an integer");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"output\": [\"b\"], \"size_dict\": {\"a\": 2}}"),
                  "output index \"b\" is on no input");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"]], \"output\": \"aa\", \"size_dict\": {\"a\": 2}}"), "the output repeats index \"a\"");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"\\ud800\"]]}"), "high surrogate not followed by a low one");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"\\udc00\"]]}"), "lone low surrogate");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"\\u12g4\"]]}"), "non-hex digit");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"\\q\"]]}"), "unknown string escape '\\q'");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\nb\"]]}"), "net.json:1:", "a line break inside a string");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\tb\"]]}"), "a control character inside a string");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"\xc3\"]]}"), "invalid UTF-8 inside a string");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a"), "the text ends inside a string");
  REQUIRE_INVALID(parse("{\"inputs\": [01]}"), "expected ',' or ']'");
  REQUIRE_INVALID(parse("{\"inputs\": [1.]}"), "no digit after '.'");
  REQUIRE_INVALID(parse("{\"inputs\": [1e]}"), "no digit in the exponent");
  REQUIRE_INVALID(parse("{\"inputs\": [tru]}"), "expected a JSON value");
  REQUIRE_INVALID(parse("{\"inputs\" [1]}"), "expected ':' after the key \"inputs\"");
  REQUIRE_INVALID(parse("{\"inputs\": [1], }"), "expected a string key");
  REQUIRE_INVALID(parse(""), "net.json:1:", "the text ends where a JSON value was expected");
  REQUIRE_INVALID(parse(std::string(300, '[') + std::string(300, ']')), "nested more than 256 deep");

  REQUIRE_RUNTIME_ERROR(read_cotengra_json_file("/nonexistent/kspin/net.json"), "cannot open the file for reading");
  const test::ScratchFile file("net.json");
  write_cotengra_json_file(file.path, parse_einsum("ab,bc->ac\n2 3\n3 4"));
  CHECK(read_cotengra_json_file(file.path).index_names == std::vector<std::string>{"a", "b", "c"});
}
