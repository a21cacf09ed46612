// Tests for kspin/tnco/einsum.hpp: equations with shapes in both layouts and apart, opt_einsum's
// symbols, the writer's round trip, and every malformed input with its line.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/einsum.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("einsum: equations with shapes in both layouts", "[tnco][formats][einsum]") {
  const Network network = parse_einsum("ab,bc->ac\n[(2, 3), (3, 4)]\n");
  CHECK(network.tensors == std::vector<std::vector<Index>>{{0, 1}, {1, 2}});
  CHECK(network.dimensions == std::vector<std::int64_t>{2, 3, 4});
  CHECK(network.output == std::vector<Index>{0, 2});
  CHECK(network.index_names == std::vector<std::string>{"a", "b", "c"});

  // One shape per line, in every spelling; blank lines and spaces anywhere; a scalar term.
  const Network lines = parse_einsum("\n  a b , b c , -> c a \n2 3\n\n(3, 4)\n()\n");
  CHECK(lines.tensors == std::vector<std::vector<Index>>{{0, 1}, {1, 2}, {}});
  CHECK(lines.output == std::vector<Index>{2, 0});
  CHECK(parse_einsum("ab,bc\n2, 3\n[3, 4]").dimensions == std::vector<std::int64_t>{2, 3, 4});
  CHECK(parse_einsum("ab,bc\n[[2, 3],\n [3, 4]]").dimensions == std::vector<std::int64_t>{2, 3, 4});
  CHECK(parse_einsum("a,a->\n[(2,), (2,)]").output.empty());

  // Implicit output: the indices seen once, sorted by code point ('A' < 'a' < U+00C0).
  const Network implicit = parse_einsum("bÀ,ab,Ac\n(2, 2)\n(2, 2)\n(2, 2)");
  std::vector<std::string> output_names;
  for (const Index i : implicit.output) output_names.push_back(implicit.index_names[static_cast<std::size_t>(i)]);
  CHECK(output_names == std::vector<std::string>{"A", "a", "c", "À"});

  // A hyperedge: b on three terms.
  CHECK(index_multiplicity(parse_einsum("ab,bc,bd->acd\n[(2,3),(3,4),(3,5)]"))[1] == 3);
}

TEST_CASE("einsum: the equation and the shapes apart", "[tnco][formats][einsum]") {
  const Network apart = parse_einsum("ab,bc->ac", {{2, 3}, {3, 4}});
  const Network together = parse_einsum("ab,bc->ac\n[(2, 3), (3, 4)]\n");
  CHECK(apart.tensors == together.tensors);
  CHECK(apart.dimensions == together.dimensions);
  CHECK(apart.output == together.output);
  CHECK(apart.index_names == together.index_names);
  CHECK(parse_einsum("ab,bc", {{2, 3}, {3, 4}}).output == std::vector<Index>{0, 2});
  REQUIRE_INVALID(parse_einsum("ab,bc->ac", {{2, 3}}), "einsum:1: the equation has 2 terms but 1 shapes are given");
  REQUIRE_INVALID(parse_einsum("ab,bc->ac", {{2, 3}, {4, 4}}), "index 'b' has dimension 4 in term 1 but 3 in term 0");
  REQUIRE_INVALID(parse_einsum("ab,bc->ac", {{2, 3}, {3}}), "the shape of term 1 has 1 dimensions, its subscripts 2");
  REQUIRE_INVALID(parse_einsum("ab\n->a", {{2, 3}}), "the equation is one line");
}

TEST_CASE("einsum: opt_einsum's symbols, Unicode, and the writer round-trips", "[tnco][formats][einsum]") {
  CHECK(einsum_symbol(0) == "a");
  CHECK(einsum_symbol(25) == "z");
  CHECK(einsum_symbol(26) == "A");
  CHECK(einsum_symbol(51) == "Z");
  CHECK(einsum_symbol(52) == "\u00C0");   // chr(192)
  CHECK(einsum_symbol(200) == "\u0154");  // 'Ŕ', opt_einsum's docstring example
  CHECK(einsum_symbol(20000) == "\u4EAC"); // '京', likewise
  CHECK(einsum_symbol(753) == "\u037D");  // the last name of cotengra's 754-index m20 JSON
  CHECK(einsum_symbol(55296) == "\uE000"); // past the surrogates: chr(i + 2048)
  REQUIRE_INVALID(einsum_symbol(55200), "einsum_symbol", "surrogate");
  REQUIRE_INVALID(einsum_symbol(0x10FFFF), "past the last Unicode code point");

  CHECK(format_einsum(parse_einsum("ab,bc->ac\n2 3\n3 4")) == "ab,bc->ac\n[(2, 3), (3, 4)]\n");
  CHECK(format_einsum(parse_einsum("a,->a\n2\n()")) == "a,->a\n[(2,), ()]\n");

  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {  // 60-90 indices: symbols past 'Z'
    Network network = test::random_network(rng, 40, 30 + 10 * trial, 5, 6);
    const std::string text = format_einsum(network);
    const Network back = parse_einsum(text);
    CHECK(test::same_network_by_label(network, back, [](Index i) { return einsum_symbol(i); }));
    CHECK(format_einsum(back) != "");
  }
}

TEST_CASE("einsum: malformed input is refused with the line", "[tnco][formats][einsum]") {
  REQUIRE_INVALID(parse_einsum("", "eq.txt"), "eq.txt:1:", "no einsum equation");
  REQUIRE_INVALID(parse_einsum("\n\nab,bc->ac\n2 3\n4 4\n", "eq.txt"), "eq.txt:5:",
                  "index 'b' has dimension 4 in term 1 but 3 in term 0");
  REQUIRE_INVALID(parse_einsum("ab,bc->ac\n2 3\n3 4 5"), "einsum:3:", "term 1 has 3 dimensions, its subscripts 2");
  REQUIRE_INVALID(parse_einsum("aba->b\n2 3 2"), "einsum:1:", "term 0 repeats index 'a' (a trace");
  REQUIRE_INVALID(parse_einsum("ab,bc->az\n2 3\n3 4"), "einsum:1:", "output index 'z' is on no input term");
  REQUIRE_INVALID(parse_einsum("ab,bc->aa\n2 3\n3 4"), "the output repeats index 'a'");
  REQUIRE_INVALID(parse_einsum("ab,bc->ac\n2 3"), "einsum:2:", "2 terms but 1 shapes");
  REQUIRE_INVALID(parse_einsum("ab->ab\n2 3\n4 5"), "einsum:3:", "1 terms but 2 shapes");
  REQUIRE_INVALID(parse_einsum("...a->a\n2"), "ellipses");
  REQUIRE_INVALID(parse_einsum("ab->a->b\n2 3"), "one '->'");
  REQUIRE_INVALID(parse_einsum("a-b\n2 3"), "one '->'");
  REQUIRE_INVALID(parse_einsum("a>b\n2 3"), "one '->'");
  REQUIRE_INVALID(parse_einsum("a->a,b\n2"), "a ',' after '->'");
  REQUIRE_INVALID(parse_einsum("a\xff->a\n2 2"), "einsum:1:", "invalid UTF-8");
  REQUIRE_INVALID(parse_einsum("ab\n2 0"), "einsum:2:", "index 'b' of term 0 has dimension 0");
  REQUIRE_INVALID(parse_einsum("ab\n2 -1"), "dimension -1");
  REQUIRE_INVALID(parse_einsum("ab\n2 x"), "einsum:2:", "expected an integer or a list, found 'x'");
  REQUIRE_INVALID(parse_einsum("ab\n(2, 3"), "einsum:2:", "missing ')'");
  REQUIRE_INVALID(parse_einsum("ab\n[(2, 3) (4)]"), "einsum:2:", "expected ',' or ']'");
  REQUIRE_INVALID(parse_einsum("ab,c\n[(2, 3),\n 4]"), "einsum:3:", "each shape must be a list or tuple");
  REQUIRE_INVALID(parse_einsum("ab\n[(2, [3])]"), "a nested list");
  REQUIRE_INVALID(parse_einsum("ab\n[(2, 3)] x"), "after the list");
  REQUIRE_INVALID(parse_einsum("ab\n2 99999999999999999999"), "out of range");

  REQUIRE_RUNTIME_ERROR(read_einsum_file("/nonexistent/kspin/eq.txt"), "/nonexistent/kspin/eq.txt",
                        "cannot open the file for reading");
  REQUIRE_RUNTIME_ERROR(read_einsum_file(std::filesystem::temp_directory_path()), "it is a directory");
  REQUIRE_RUNTIME_ERROR(write_einsum_file("/nonexistent/kspin/eq.txt", parse_einsum("a\n2")), "cannot open the file for writing");
  const test::ScratchFile file("eq.txt");
  write_einsum_file(file.path, parse_einsum("ab,bc->ac\n2 3\n3 4"));
  CHECK(read_einsum_file(file.path).dimensions == std::vector<std::int64_t>{2, 3, 4});
  tnco::detail::write_text_file(file.path, "ab,bc->ac\n2 3\n4 5\n");
  REQUIRE_INVALID(read_einsum_file(file.path), file.path.string() + ":3:", "index 'b'");
}
