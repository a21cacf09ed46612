// Tests for kspin/tnco/formats.hpp: einsum, cotengra JSON, RLSolver lists and paths (reading,
// writing, round trips, and every malformed input with its line), and the tensor train / ring
// with their left-to-right and balanced contraction costs.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/formats.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

using namespace kspin;
using namespace kspin::tnco;

namespace {
// A scratch file under the system's temporary folder, removed at the end of the scope.
struct FormatsTestFile {
  std::filesystem::path path;
  explicit FormatsTestFile(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("kspin_tnco_formats_" + name)) {}
  ~FormatsTestFile() {
    std::error_code error;
    std::filesystem::remove(path, error);
  }
};

// Whether b is a with its indices renumbered by name: b's index named `label(i)` stands for a's i.
bool formats_test_same_network(const Network& a, const Network& b, const std::function<std::string(Index)>& label) {
  if (a.tensors.size() != b.tensors.size() || a.dimensions.size() != b.dimensions.size()) return false;
  std::map<std::string, Index> id_in_b;
  for (Index i = 0; i < b.index_count(); ++i) id_in_b[tnco::detail::label_text(b, i)] = i;
  std::vector<Index> to_b(a.dimensions.size());
  for (Index i = 0; i < a.index_count(); ++i) {
    const auto it = id_in_b.find(label(i));
    if (it == id_in_b.end()) return false;
    to_b[static_cast<std::size_t>(i)] = it->second;
    if (a.dimensions[static_cast<std::size_t>(i)] != b.dimensions[static_cast<std::size_t>(it->second)]) return false;
  }
  const auto mapped = [&](const std::vector<Index>& list) {
    std::vector<Index> out;
    for (const Index i : list) out.push_back(to_b[static_cast<std::size_t>(i)]);
    return out;
  };
  for (std::size_t t = 0; t < a.tensors.size(); ++t)
    if (mapped(a.tensors[t]) != b.tensors[t]) return false;
  return mapped(a.output) == b.output;
}
}  // namespace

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
    CHECK(formats_test_same_network(network, back, [](Index i) { return einsum_symbol(i); }));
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
  const FormatsTestFile file("eq.txt");
  write_einsum_file(file.path, parse_einsum("ab,bc->ac\n2 3\n3 4"));
  CHECK(read_einsum_file(file.path).dimensions == std::vector<std::int64_t>{2, 3, 4});
  tnco::detail::write_text_file(file.path, "ab,bc->ac\n2 3\n4 5\n");
  REQUIRE_INVALID(read_einsum_file(file.path), file.path.string() + ":3:", "index 'b'");
}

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
  CHECK(formats_test_same_network(random, parse_cotengra_json(format_cotengra_json(random)),
                                  [&](Index i) { return tnco::detail::label_text(random, i); }));
}

TEST_CASE("cotengra JSON: malformed input is refused with the line", "[tnco][formats][json]") {
  const auto parse = [](const std::string& text) { return parse_cotengra_json(text, "net.json"); };
  REQUIRE_INVALID(parse("{\n\"inputs\": [[\"a\"]]\n\"size_dict\": {}}"), "net.json:3:", "expected ',' or '}'");
  REQUIRE_INVALID(parse("{\"inputs\": [[\"a\"] [\"b\"]]}"), "net.json:1:", "expected ',' or ']'");
  REQUIRE_INVALID(parse("{\"inputs\": [], \"size_dict\": {}} x"), "after the JSON value");
  REQUIRE_INVALID(parse("{\"inputs\": [],\n \"inputs\": []}"), "net.json:2:", "repeats the key \"inputs\"");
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
  const FormatsTestFile file("net.json");
  write_cotengra_json_file(file.path, parse_einsum("ab,bc->ac\n2 3\n3 4"));
  CHECK(read_cotengra_json_file(file.path).index_names == std::vector<std::string>{"a", "b", "c"});
}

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

  const FormatsTestFile file("adjacency.txt");
  write_rlsolver_file(file.path, network);
  CHECK(read_rlsolver_file(file.path, 4).dimensions == std::vector<std::int64_t>{4, 4, 4, 4});
  REQUIRE_RUNTIME_ERROR(read_rlsolver_file("/nonexistent/kspin/l.txt"), "cannot open the file for reading");
}

TEST_CASE("tensor train and ring: structure, validation and data", "[tnco][formats][train]") {
  const Network train = tensor_train(4, 3, 2);
  CHECK(train.tensors == std::vector<std::vector<Index>>{{0, 4}, {4, 1, 5}, {5, 2, 6}, {6, 3}});
  CHECK(train.dimensions == std::vector<std::int64_t>{2, 2, 2, 2, 3, 3, 3});
  CHECK(train.output == std::vector<Index>{0, 1, 2, 3});
  CHECK(train.index_names[4] == "b0");
  const Network ring = tensor_ring(4);
  CHECK(ring.tensors == std::vector<std::vector<Index>>{{7, 0, 4}, {4, 1, 5}, {5, 2, 6}, {6, 3, 7}});
  CHECK(index_multiplicity(ring) == std::vector<Index>{1, 1, 1, 1, 2, 2, 2, 2});
  REQUIRE_INVALID(tensor_train(1), "tensor_train", "cores must be >= 2, got 1");
  REQUIRE_INVALID(tensor_ring(2), "tensor_ring", "cores must be >= 3, got 2");
  REQUIRE_INVALID(tensor_train(5, 0), "bond_dimension must be >= 1");
  REQUIRE_INVALID(tensor_ring(5, 2, 0), "physical_dimension must be >= 1");
  REQUIRE_INVALID(tensor_train(Index{1} << 25), "cores must be <= 2^24");

  // The ring is a valid network the dense contractor agrees on.
  Rng rng(4);
  const Network small_ring = tensor_ring(5, 2, 2);
  const NetworkValues values = test::random_values(rng, small_ring);
  const DenseTensor direct = contract_directly(small_ring, values);
  const DenseTensor along = contract_along(small_ring, values, test::random_ssa_path(rng, 5));
  double error = 0;
  for (std::size_t k = 0; k < direct.values.size(); ++k) error = std::max(error, std::abs(direct.values[k] - along.values[k]));
  CHECK(error < 1e-12);
}

namespace {
// ((0 1) 2) ... (N-1): SSA steps (0, 1) -> N, (N, 2) -> N + 1, ...
SsaPath formats_test_left_to_right(Index cores) {
  SsaPath path{{{0, 1}}};
  for (Index k = 2; k < cores; ++k) path.steps.push_back({cores + k - 2, k});
  return path;
}
}  // namespace

TEST_CASE("tensor train: the left-to-right cost is 3 * 2^(N+1) - 16, the balanced one ~2^(N+1)",
          "[tnco][formats][train]") {
  for (Index n = 2; n <= 40; ++n) {
    const ContractionCost cost = contraction_cost(tensor_train(n), formats_test_left_to_right(n));
    CHECK(cost.flops.to_double() == 3.0 * std::ldexp(1.0, static_cast<int>(n + 1)) - 16.0);
    CHECK(cost.log2_width == Approx(static_cast<double>(n)));  // the last result: all N legs
  }
  // General dimensions: F = sum_{k=2}^{N-1} D^2 d^k + D d^N; N = 6, D = 3, d = 2.
  CHECK(contraction_cost(tensor_train(6, 3, 2), formats_test_left_to_right(6)).flops.to_double() ==
        9.0 * (4 + 8 + 16 + 32) + 3.0 * 64);

  // N = 100: left to right log10 F = log10(3 * 2^101 - 16) = 30.881; two halves of 50 cores
  // built separately and joined last cost 2^101 + 2 (2^53 - 16), log10 F = 101 log10 2 = 30.404.
  const Index n = 100;
  const double left_to_right = contraction_cost(tensor_train(n), formats_test_left_to_right(n)).log10_flops();
  CHECK(left_to_right == Approx(std::log10(3.0) + 101 * std::log10(2.0)).epsilon(1e-12));
  SsaPath halves;
  Index next = n, left = 0, right = n - 1;
  halves.steps.push_back({0, 1});  // left half: cores 0..49
  left = next++;
  for (Index k = 2; k < 50; ++k, left = next++) halves.steps.push_back({left, k});
  halves.steps.push_back({n - 1, n - 2});  // right half: cores 99..50
  right = next++;
  for (Index k = n - 3; k >= 50; --k, right = next++) halves.steps.push_back({right, k});
  halves.steps.push_back({left, right});
  const ContractionCost balanced = contraction_cost(tensor_train(n), halves);
  CHECK(balanced.log10_flops() == Approx(101 * std::log10(2.0)).epsilon(1e-13));
  CHECK(std::abs(balanced.log10_flops() - 30.404) < 5e-4);
}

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

  const FormatsTestFile file("path.json");
  write_path_file(file.path, linear);
  CHECK(read_linear_path_file(file.path, 4).steps == linear.steps);
  write_path_file(file.path, ssa);
  CHECK(read_ssa_path_file(file.path, 4).steps == ssa.steps);
  REQUIRE_RUNTIME_ERROR(read_ssa_path_file("/nonexistent/kspin/p.json"), "cannot open the file for reading");
  REQUIRE_RUNTIME_ERROR(write_path_file("/nonexistent/kspin/p.json", ssa), "cannot open the file for writing");
}
