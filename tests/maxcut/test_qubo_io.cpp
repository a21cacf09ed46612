// Tests for kspin/maxcut/qubo_io.hpp: each format read from embedded text with its conventions
// (1- or 0-based ids, x'Qx or the coefficients themselves, the sense, spin variables), written
// and read back, and every kind of bad file refused with the file, the line and the reason.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

#include <sstream>
#include <string>

using namespace kspin;
using namespace kspin::maxcut;

namespace {

Qubo parse_text(const std::string& text, QuboFormat format, Index problem = 1) {
  std::istringstream in(text);
  return parse_qubo(in, "test.txt", QuboReadOptions{format, problem});
}

// The objective of every assignment of a small problem.
std::vector<double> all_objectives(const Qubo& qubo) {
  std::vector<double> values;
  for (std::uint64_t code = 0; code < (std::uint64_t{1} << qubo.variable_count); ++code) {
    Assignment x(static_cast<std::size_t>(qubo.variable_count));
    for (Index i = 0; i < qubo.variable_count; ++i) x[i] = (code >> i) & 1u;
    values.push_back(qubo_objective(qubo, x));
  }
  return values;
}

// The symmetric matrix Q = [[4, -3, 0], [-3, 2, 1], [0, 1, -5]]: f = x'Qx.
double matrix_objective(int x0, int x1, int x2) {
  const int x[3] = {x0, x1, x2};
  const int q[3][3] = {{4, -3, 0}, {-3, 2, 1}, {0, 1, -5}};
  int f = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f += q[i][j] * x[i] * x[j];
  return f;
}

}  // namespace

TEST_CASE("the matrix formats (OR-Library, MQLib) read x'Qx with 1-based ids and maximize", "[maxcut][qubo][io]") {
  const std::string mqlib = "# a comment\n3 5\n1 1 4\n2 2 2\n3 3 -5\n1 2 -3\n3 2 1\n";
  const std::string orlib = "2\n2 1\n1 2 7\n3 5\n1 1 4\n2 2 2\n3 3 -5\n1 2 -3\n2 3 1\n";
  for (const Qubo& qubo : {parse_text(mqlib, QuboFormat::mqlib), parse_text(orlib, QuboFormat::orlib, 2)}) {
    CHECK(qubo.variable_count == 3);
    CHECK(qubo.sense == Sense::maximize);
    for (int code = 0; code < 8; ++code)
      CHECK(qubo_objective(qubo, {static_cast<std::uint8_t>(code & 1), static_cast<std::uint8_t>((code >> 1) & 1),
                                  static_cast<std::uint8_t>((code >> 2) & 1)}) ==
            matrix_objective(code & 1, (code >> 1) & 1, (code >> 2) & 1));
  }
  const Qubo first = parse_text(orlib, QuboFormat::orlib, 1);
  CHECK(first.variable_count == 2);
  CHECK(qubo_objective(first, {1, 1}) == 14);  // q_12 = q_21 = 7
  std::istringstream in(orlib);
  CHECK(parse_orlib_problems(in, "test.txt").size() == 2);
}

TEST_CASE("qbsolv's .qubo and dimod's COO read the coefficients with 0-based ids and minimize", "[maxcut][qubo][io]") {
  const std::string qbsolv = "c a comment\nc\np qubo 0 4 2 2\n0 0 3\n2 2 -1\n0 1 -4\n1 3 2.5\nc trailing comment\n";
  const Qubo q = parse_text(qbsolv, QuboFormat::qbsolv);
  CHECK(q.variable_count == 4);
  CHECK(q.sense == Sense::minimize);
  CHECK(qubo_objective(q, {1, 1, 1, 1}) == 3 - 1 - 4 + 2.5);
  CHECK(qubo_objective(q, {0, 1, 0, 1}) == 2.5);
  const std::string coo = "0 0 3\n2 2 -1\n0 1 -4\n3 1 2.5\n";
  CHECK(all_objectives(parse_text(coo, QuboFormat::coo)) == all_objectives(q));
  CHECK(all_objectives(parse_text("# vartype=BINARY\n" + coo, QuboFormat::coo)) == all_objectives(q));
}

TEST_CASE("dimod's COO with vartype=SPIN: f(x) is the spin energy at s = 2x - 1", "[maxcut][qubo][io]") {
  // E(s) = 2 s0 - s2 + 3 s0 s1 - 1.5 s1 s2
  const Qubo qubo = parse_text("# vartype=SPIN\n0 0 2\n2 2 -1\n0 1 3\n1 2 -1.5\n", QuboFormat::coo);
  for (int code = 0; code < 8; ++code) {
    const int s0 = code & 1 ? 1 : -1, s1 = code & 2 ? 1 : -1, s2 = code & 4 ? 1 : -1;
    const Assignment x{static_cast<std::uint8_t>(code & 1), static_cast<std::uint8_t>((code >> 1) & 1),
                       static_cast<std::uint8_t>((code >> 2) & 1)};
    CHECK(qubo_objective(qubo, x) == 2.0 * s0 - s2 + 3.0 * s0 * s1 - 1.5 * s1 * s2);
  }
  REQUIRE_INVALID(write_qubo_file("unused.qubo", qubo, QuboFormat::qbsolv), "has no constant term", "offset");
}

TEST_CASE("every format writes what it reads back", "[maxcut][qubo][io]") {
  Rng rng(5);
  Qubo qubo;
  qubo.variable_count = 9;
  for (Index i = 0; i < 9; ++i) qubo.linear.push_back(i == 8 ? 0.0 : static_cast<double>(rng.uniform_int(-5, 5)));
  for (Index i = 0; i < 9; ++i)
    for (Index j = i + 1; j < 7; ++j)  // variable 7 only in the pair below, variable 8 in no term
      if (rng.bernoulli(0.5)) qubo.couplings.push_back({j, i, static_cast<double>(rng.uniform_int(-7, 7))});
  qubo.couplings.push_back({0, 7, 0.25});
  for (const QuboFormat format : {QuboFormat::orlib, QuboFormat::mqlib, QuboFormat::qbsolv, QuboFormat::coo}) {
    INFO(to_string(format));
    std::ostringstream out;
    write_qubo(out, qubo, format);
    const Qubo back = parse_text(out.str(), format);
    CHECK(back.variable_count == 9);
    CHECK(back.sense == default_sense(format));
    CHECK(all_objectives(back) == all_objectives(qubo));
  }
}

TEST_CASE("bad QUBO files are refused with the file, the line and the reason", "[maxcut][qubo][io]") {
  using F = QuboFormat;
  // qbsolv
  REQUIRE_INVALID(parse_text("", F::qbsolv), "test.txt", "empty file");
  // finite numbers whose sum overflows, refused on reading (kspin-maxcut --evaluate printed -inf)
  REQUIRE_INVALID(parse_text("p qubo 0 2 2 0\n0 0 -1.7e308\n1 1 -1.7e308\n", F::qbsolv), "test.txt",
                  "the coefficients' absolute sum exceeds 1e307");
  CHECK(parse_text("p qubo 0 2 0 1\n0 1 2.5e300\n", F::qbsolv).couplings.size() == 1);
  REQUIRE_INVALID(parse_text("c x\n0 0 1\n", F::qbsolv), "test.txt:2", "p qubo 0 maxNodes nNodes nCouplers");
  REQUIRE_INVALID(parse_text("p qubo 0 3 1\n", F::qbsolv), "test.txt:1", "p qubo 0 maxNodes");
  REQUIRE_INVALID(parse_text("p qubo 0 x 1 0\n", F::qbsolv), "test.txt:1", "maxNodes must be an integer", "'x'");
  REQUIRE_INVALID(parse_text("p qubo 0 3 1 0\n0 0 1\np qubo 0 3 1 0\n", F::qbsolv), "test.txt:3", "a second \"p\" line");
  REQUIRE_INVALID(parse_text("p qubo 0 3 0 1\n2 1 1\n", F::qbsolv), "test.txt:2", "i < j", "2 > 1");
  REQUIRE_INVALID(parse_text("p qubo 0 3 1 0\n0 0 1\n1 1 1\n", F::qbsolv), "test.txt:3", "more diagonal lines", "nNodes = 1");
  REQUIRE_INVALID(parse_text("p qubo 0 3 0 1\n0 1 1\n0 2 1\n", F::qbsolv), "test.txt:3", "more coupler lines");
  REQUIRE_INVALID(parse_text("p qubo 0 3 1 1\n0 0 1\n", F::qbsolv), "test.txt:2", "1 of the 1 diagonal lines", "0 of the 1 coupler");
  REQUIRE_INVALID(parse_text("p qubo 0 3 0 2\n0 1 1\n0 1 2\n", F::qbsolv), "test.txt:3", "duplicate pair", "line 2");
  REQUIRE_INVALID(parse_text("p qubo 0 3 2 0\n1 1 1\n1 1 2\n", F::qbsolv), "test.txt:3", "duplicate diagonal entry (1, 1)", "line 2");
  REQUIRE_INVALID(parse_text("p qubo 0 3 0 1\n0 3 1\n", F::qbsolv), "test.txt:2", "variable id 3 is outside [0, 2]");
  REQUIRE_INVALID(parse_text("p qubo 0 3 0 1\n0 1 nan\n", F::qbsolv), "test.txt:2", "coefficient 'nan' is not a finite number");
  REQUIRE_INVALID(parse_text("p qubo 0 3 0 1\n0 1.5 1\n", F::qbsolv), "test.txt:2", "variable id '1.5' is not an integer");
  // OR-Library
  REQUIRE_INVALID(parse_text("", F::orlib), "empty file", "number of problems");
  REQUIRE_INVALID(parse_text("1 2\n", F::orlib), "test.txt:1", "the number of problems");
  REQUIRE_INVALID(parse_text("1\n2 1\n1 2 3\n", F::orlib, 2), "test.txt:1", "holds 1 problems; problem 2");
  REQUIRE_INVALID(parse_text("2\n2 1\n1 2 3\n", F::orlib), "the file ends before problem 2");
  REQUIRE_INVALID(parse_text("1\n2 2\n1 2 3\n", F::orlib), "the file ends after 1 of the 2 entries");
  REQUIRE_INVALID(parse_text("1\n2 1\n1 2 3\n1 1 1\n", F::orlib), "test.txt:4", "a line after the last of the file's 1 problems");
  REQUIRE_INVALID(parse_text("1\n2 2\n1 2 3\n2 1 3\n", F::orlib), "test.txt:4", "duplicate pair: it repeats the pair of line 3");
  REQUIRE_INVALID(parse_text("1\n2 4\n1 2 3\n", F::orlib), "test.txt:2", "the entry count nnz must be an integer in [0, 3]");
  REQUIRE_INVALID(parse_text("1\n2 1\n0 2 3\n", F::orlib), "test.txt:3", "variable id 0 is outside [1, 2]");
  // MQLib
  REQUIRE_INVALID(parse_text("# only a comment\n", F::mqlib), "empty file: no \"n m\" header");
  REQUIRE_INVALID(parse_text("2 1\n1 2\n", F::mqlib), "test.txt:2", "an entry line must be \"i j q\", found 2 tokens");
  REQUIRE_INVALID(parse_text("2 1\n1 2 1\n2 2 1\n", F::mqlib), "test.txt:3", "a line after the entries of the header");
  REQUIRE_INVALID(parse_text("2 1\n1 2 1\n", F::mqlib, 2), "problem must be 1");
  // COO
  REQUIRE_INVALID(parse_text("# vartype=SPIN\n", F::coo), "no \"u v bias\" lines");
  REQUIRE_INVALID(parse_text("# vartype=INTEGER\n0 1 1\n", F::coo), "test.txt:1", "vartype must be BINARY or SPIN");
  REQUIRE_INVALID(parse_text("# vartype=SPIN\n# vartype=SPIN\n0 1 1\n", F::coo), "test.txt:2", "a second vartype line");
  REQUIRE_INVALID(parse_text("0 1 1\n1 0 2\n", F::coo), "test.txt:2", "duplicate pair", "line 1");
  REQUIRE_INVALID(parse_text("0 -1 1\n", F::coo), "test.txt:1", "variable id -1 is outside");
  REQUIRE_INVALID(parse_text("0 1 1 4\n", F::coo), "test.txt:1", "\"u v bias\", found 4 tokens");
  // A few bytes that would ask for gigabytes (the fuzzer's first finding): at most 2^24 variables.
  REQUIRE_INVALID(parse_text("0 2000000000 1\n", F::coo), "test.txt:1", "variable id 2000000000 is outside [0, 16777215]");
  REQUIRE_INVALID(parse_text("p qubo 0 2147483000 0 0\n", F::qbsolv), "test.txt:1", "maxNodes must be an integer in [1, 16777216]");
  REQUIRE_INVALID((QuboReadOptions{F::orlib, 0}.validate()), "problem must be >= 1");
  REQUIRE_RUNTIME_ERROR(read_qubo("/nonexistent/kspin.qubo"), "/nonexistent/kspin.qubo", "cannot open");
}

TEST_CASE("0/1 solution files are read exactly and refused with a reason", "[maxcut][qubo][io]") {
  std::istringstream good("1 0\n# a comment\n1\n");
  CHECK(parse_assignment(good, "x.txt", 3) == Assignment{1, 0, 1});
  std::istringstream two("1 2 0\n");
  REQUIRE_INVALID(parse_assignment(two, "x.txt", 3), "x.txt:1", "a value must be 0 or 1, got '2'");
  std::istringstream few("1 0\n");
  REQUIRE_INVALID(parse_assignment(few, "x.txt", 3), "has 2 values, the problem has 3 variables");
  std::istringstream many("1 0 1\n1\n");
  REQUIRE_INVALID(parse_assignment(many, "x.txt", 3), "x.txt:2", "more than the 3 variables");
  const testing::TemporaryFile file("qubo_solution.txt");
  write_assignment_file(file.path, {0, 1, 1, 0});
  CHECK(read_assignment(file.path, 4) == Assignment{0, 1, 1, 0});
}
