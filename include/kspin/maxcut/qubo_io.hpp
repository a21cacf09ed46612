// kspin/maxcut/qubo_io.hpp - the QUBO file formats the field writes, read and written, and 0/1
// solution files. Errors name the file and the line (std::invalid_argument); a file that cannot be
// opened, read or written raises std::runtime_error (kspin/core/error.hpp).
//
//   orlib   Beasley's OR-Library: the number of problems, then per problem "n nnz" and nnz lines
//           "i j q" (1-based) of the symmetric matrix Q, each entry once: f = x'Qx, so a_i = q_ii
//           and w_ij = 2 q_ij; maximized.
//   mqlib   MQLib's single problem: "n m", then m lines "i j q" (1-based) as in orlib; lines that
//           start with '#' are comments; maximized.
//   qbsolv  qbsolv's .qubo: "c" comment lines, "p qubo 0 maxNodes nNodes nCouplers", then nNodes
//           lines "i i a_i" and nCouplers lines "i j w_ij" with i < j (0-based): the coefficients
//           themselves; minimized (qbsolv's default).
//   coo     dimod's COO text: lines "u v bias" (0-based), the coefficients themselves, '#'
//           comments, "# vartype=BINARY" (the default) or "# vartype=SPIN" for variables in
//           {-1, +1}, turned into x = (s + 1) / 2 with an offset; minimized (dimod's energies).
// Each reader rejects a pair or a diagonal entry given twice, a missing or malformed header, a
// token that is not a number, a NaN or infinite value, an id out of range and more than 2^24
// variables.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/graph_io.hpp"
#include "kspin/maxcut/qubo.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::maxcut {

enum class QuboFormat { orlib, mqlib, qbsolv, coo };

inline std::string_view to_string(QuboFormat format) {
  switch (format) {
    case QuboFormat::orlib: return "orlib";
    case QuboFormat::mqlib: return "mqlib";
    case QuboFormat::qbsolv: return "qubo";
    case QuboFormat::coo: return "coo";
  }
  return "?";
}

// The sense a format's problems have unless the caller says otherwise.
inline Sense default_sense(QuboFormat format) {
  return format == QuboFormat::orlib || format == QuboFormat::mqlib ? Sense::maximize : Sense::minimize;
}

struct QuboReadOptions {
  QuboFormat format = QuboFormat::qbsolv;
  // OR-Library files hold several problems: the one to read, 1-based (default 1).
  Index problem = 1;

  void validate() const {
    detail::require(problem >= 1, "QuboReadOptions", "problem must be >= 1 (1-based), got ", problem);
  }
};

namespace detail {

// The most variables a file may declare (2^24): the readers allocate per variable, and a header
// or a COO id of 2^31 in a file of a few bytes would otherwise ask for tens of GB (a fuzzer's
// first finding). A larger problem can still be built in code (validate_qubo's bound).
constexpr long long max_qubo_variables = 1LL << 24;

// Collects the terms of one problem, rejecting repeats with the lines of both.
class QuboBuilder {
 public:
  QuboBuilder(std::string_view source, Index variables, bool matrix_form, long long base)
      : source_(source), matrix_form_(matrix_form), base_(base) {
    qubo_.variable_count = variables;
    qubo_.linear.assign(static_cast<std::size_t>(variables), 0.0);
    linear_line_.assign(static_cast<std::size_t>(variables), 0);
  }

  // One term "i j value" with 0-based ids (already checked against the range).
  void add(Index i, Index j, double value, std::size_t line) {
    if (i == j) {
      if (linear_line_[i] != 0)
        fail_at(source_, line, "duplicate diagonal entry (", i + base_, ", ", i + base_, "): it repeats line ",
                linear_line_[i]);
      linear_line_[i] = line;
      qubo_.linear[i] = value;
      return;
    }
    qubo_.couplings.push_back({i, j, matrix_form_ ? 2.0 * value : value});  // w_ij = 2 q_ij of x'Qx
    pair_lines_.push_back(line);
  }

  Qubo finish(Sense sense) {
    reject_duplicate_pairs(source_, qubo_.couplings, pair_lines_, "pair", [](const QuboCoupling& c) {
      return std::pair(std::min(c.i, c.j), std::max(c.i, c.j));
    });
    qubo_.sense = sense;
    return std::move(qubo_);
  }

 private:
  std::string_view source_;
  bool matrix_form_;
  long long base_;
  Qubo qubo_;
  std::vector<std::size_t> linear_line_;
  std::vector<std::size_t> pair_lines_;  // the line of each coupling
};

// Reads the count token of a header as an integer in [low, high], naming it on failure.
inline long long header_count(std::string_view source, std::size_t line, std::string_view token, long long low,
                              long long high, std::string_view name) {
  long long value = 0;
  if (!parse_integer_token(token, low, high, value))
    fail_at(source, line, name, " must be an integer in [", low, ", ", high, "], got ", quoted_excerpt(token));
  return value;
}

// Parses the tokens "i j value" of a term line: ids in [base, base + variables), a finite value.
inline void parse_term(std::string_view source, std::size_t line, const std::string_view* tokens, long long base,
                       long long variables, Index& i, Index& j, double& value) {
  long long ids[2];
  for (int t = 0; t < 2; ++t) {
    if (!parse_integer_token(tokens[t], std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max(),
                             ids[t]))
      fail_at(source, line, "variable id ", quoted_excerpt(tokens[t]), " is not an integer");
    if (ids[t] < base || ids[t] >= base + variables)
      fail_at(source, line, "variable id ", ids[t], " is outside [", base, ", ", base + variables - 1, "]");
  }
  if (!parse_real_token(tokens[2], value))
    fail_at(source, line, "coefficient ", quoted_excerpt(tokens[2]), " is not a finite number");
  i = static_cast<Index>(ids[0] - base);
  j = static_cast<Index>(ids[1] - base);
}

// The next line with a token, its tokens in `tokens` (at most `capacity`); false at the end.
// Lines that `is_comment` accepts are skipped.
template <class IsComment>
bool next_content_line(std::istream& in, std::string& line, std::size_t& line_number, std::string_view* tokens,
                       std::size_t capacity, std::size_t& count, IsComment&& is_comment) {
  while (std::getline(in, line)) {
    ++line_number;
    if (is_comment(std::string_view(line))) continue;
    count = split_tokens(line, false, tokens, capacity);
    if (count > 0) return true;
  }
  return false;
}

inline bool starts_with_hash(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first != std::string_view::npos && line[first] == '#';
}

// The problems of an OR-Library (orlib) or MQLib file; `only_problem` (1-based) keeps one, 0 all.
inline std::vector<Qubo> parse_matrix_problems(std::istream& in, std::string_view source, bool orlib,
                                               Index only_problem) {
  std::string line;
  std::size_t line_number = 0, count = 0;
  std::string_view tokens[3];
  const auto comment = [&](std::string_view text) { return !orlib && starts_with_hash(text); };
  long long problems = 1;
  if (orlib) {
    if (!next_content_line(in, line, line_number, tokens, 3, count, comment))
      fail(source, "empty file: no number of problems");
    if (count != 1) fail_at(source, line_number, "the first line must be the number of problems, found ", count, " tokens");
    problems = header_count(source, line_number, tokens[0], 1, 1000000, "the number of problems");
    if (only_problem > problems)
      fail_at(source, line_number, "the file holds ", problems, " problems; problem ", only_problem, " was asked for");
  }
  std::vector<Qubo> read;
  for (long long p = 1; p <= problems; ++p) {
    if (!next_content_line(in, line, line_number, tokens, 3, count, comment))
      fail(source, orlib ? "the file ends before problem " : "empty file: no \"n m\" header", orlib ? std::to_string(p) : "");
    if (count != 2) fail_at(source, line_number, "the header must be \"n ", orlib ? "nnz" : "m", "\" (2 numbers), found ", count, " tokens");
    const long long n = header_count(source, line_number, tokens[0], 1, max_qubo_variables, "the variable count n");
    const long long entries = header_count(source, line_number, tokens[1], 0, n * (n + 1) / 2,
                                           orlib ? "the entry count nnz" : "the entry count m");
    QuboBuilder builder(source, static_cast<Index>(n), /*matrix_form=*/true, 1);
    for (long long e = 0; e < entries; ++e) {
      if (!next_content_line(in, line, line_number, tokens, 3, count, comment))
        fail_at(source, line_number, "the file ends after ", e, " of the ", entries, " entries of the header");
      if (count != 3) fail_at(source, line_number, "an entry line must be \"i j q\", found ", count, " tokens");
      Index i = 0, j = 0;
      double value = 0;
      parse_term(source, line_number, tokens, 1, n, i, j, value);
      builder.add(i, j, value, line_number);
    }
    Qubo qubo = builder.finish(Sense::maximize);
    if (!orlib || only_problem == 0 || p == only_problem) read.push_back(std::move(qubo));
  }
  if (next_content_line(in, line, line_number, tokens, 3, count, comment))
    fail_at(source, line_number, orlib ? "a line after the last of the file's " : "a line after the ",
            orlib ? std::to_string(problems) + " problems" : std::string("entries of the header"));
  if (in.bad()) fail_io(source, "read error after line ", line_number);
  return read;
}

inline Qubo parse_qbsolv(std::istream& in, std::string_view source) {
  std::string line;
  std::size_t line_number = 0, count = 0;
  std::string_view tokens[6];
  const auto comment = [](std::string_view text) {
    const std::size_t first = text.find_first_not_of(" \t\r");
    return first != std::string_view::npos && text[first] == 'c' &&
           (first + 1 == text.size() || text[first + 1] == ' ' || text[first + 1] == '\t' || text[first + 1] == '\r');
  };
  if (!next_content_line(in, line, line_number, tokens, 6, count, comment))
    fail(source, "empty file: no \"p qubo 0 maxNodes nNodes nCouplers\" line");
  if (tokens[0] != "p" || count != 6 || tokens[1] != "qubo")
    fail_at(source, line_number, "the first line after the comments must be \"p qubo 0 maxNodes nNodes nCouplers\"");
  const long long n = header_count(source, line_number, tokens[3], 1, max_qubo_variables, "maxNodes");
  const long long nodes = header_count(source, line_number, tokens[4], 0, n, "nNodes");
  const long long couplers = header_count(source, line_number, tokens[5], 0, n * (n - 1) / 2, "nCouplers");
  QuboBuilder builder(source, static_cast<Index>(n), /*matrix_form=*/false, 0);
  long long nodes_read = 0, couplers_read = 0;
  while (next_content_line(in, line, line_number, tokens, 6, count, comment)) {
    if (tokens[0] == "p") fail_at(source, line_number, "a second \"p\" line");
    if (count != 3) fail_at(source, line_number, "a line must be \"i i a\" or \"i j w\", found ", count, " tokens");
    Index i = 0, j = 0;
    double value = 0;
    parse_term(source, line_number, tokens, 0, n, i, j, value);
    if (i > j) fail_at(source, line_number, "a coupler must have i < j, got ", i, " > ", j);
    if (i == j && ++nodes_read > nodes) fail_at(source, line_number, "more diagonal lines than the nNodes = ", nodes, " of the header");
    if (i < j && ++couplers_read > couplers)
      fail_at(source, line_number, "more coupler lines than the nCouplers = ", couplers, " of the header");
    builder.add(i, j, value, line_number);
  }
  if (in.bad()) fail_io(source, "read error after line ", line_number);
  if (nodes_read < nodes || couplers_read < couplers)
    fail_at(source, line_number, "the file ends after ", nodes_read, " of the ", nodes, " diagonal lines and ",
            couplers_read, " of the ", couplers, " coupler lines of the header");
  return builder.finish(Sense::minimize);
}

inline Qubo parse_coo(std::istream& in, std::string_view source) {
  struct Term {
    Index i, j;
    double value;
    std::size_t line;
  };
  std::vector<Term> terms;
  std::string line;
  std::size_t line_number = 0;
  std::string_view tokens[3];
  bool spin = false;
  std::size_t vartype_line = 0;
  long long largest = -1;
  while (std::getline(in, line)) {
    ++line_number;
    if (starts_with_hash(line)) {
      std::string text;
      for (const char c : line)
        if (c != ' ' && c != '\t' && c != '\r') text += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (text.rfind("#vartype=", 0) == 0) {
        if (vartype_line != 0) fail_at(source, line_number, "a second vartype line (the first is line ", vartype_line, ")");
        vartype_line = line_number;
        const std::string type = text.substr(9);
        if (type == "spin") spin = true;
        else if (type != "binary") fail_at(source, line_number, "vartype must be BINARY or SPIN, got ", quoted_excerpt(type));
      }
      continue;
    }
    const std::size_t count = split_tokens(line, false, tokens, 3);
    if (count == 0) continue;
    if (count != 3) fail_at(source, line_number, "a line must be \"u v bias\", found ", count, " tokens");
    Index i = 0, j = 0;
    double value = 0;
    parse_term(source, line_number, tokens, 0, max_qubo_variables, i, j, value);
    largest = std::max<long long>({largest, i, j});
    terms.push_back({i, j, value, line_number});
  }
  if (in.bad()) fail_io(source, "read error after line ", line_number);
  if (terms.empty()) fail(source, "no \"u v bias\" lines: the problem is empty");
  QuboBuilder builder(source, static_cast<Index>(largest + 1), /*matrix_form=*/false, 0);
  for (const Term& t : terms) builder.add(t.i, t.j, t.value, t.line);
  Qubo qubo = builder.finish(Sense::minimize);
  if (spin) {
    // s = 2x - 1: h s = 2h x - h;  J s_u s_v = 4J x_u x_v - 2J x_u - 2J x_v + J.
    double offset = 0;
    for (double& h : qubo.linear) {
      offset -= h;
      h *= 2.0;
    }
    for (QuboCoupling& c : qubo.couplings) {
      qubo.linear[c.i] -= 2.0 * c.weight;
      qubo.linear[c.j] -= 2.0 * c.weight;
      offset += c.weight;
      c.weight *= 4.0;
    }
    qubo.offset = offset;
  }
  return qubo;
}

}  // namespace detail

// Every problem of an OR-Library file, in order.
inline std::vector<Qubo> parse_orlib_problems(std::istream& in, std::string_view source) {
  std::vector<Qubo> problems = detail::parse_matrix_problems(in, source, /*orlib=*/true, 0);
  for (const Qubo& qubo : problems) detail::require_bounded_sum(qubo, source);
  return problems;
}

// Reads one problem from `in`; `source` names it in error messages ("bqp50.txt:17: ..."). The
// problem's sense is default_sense(options.format); set qubo.sense to change it.
inline Qubo parse_qubo(std::istream& in, std::string_view source, const QuboReadOptions& options = {}) {
  options.validate();
  detail::require(options.format == QuboFormat::orlib || options.problem == 1, "QuboReadOptions",
                  "problem must be 1 for a single-problem format");
  Qubo qubo;
  switch (options.format) {
    case QuboFormat::orlib: qubo = std::move(detail::parse_matrix_problems(in, source, true, options.problem).front()); break;
    case QuboFormat::mqlib: qubo = std::move(detail::parse_matrix_problems(in, source, false, 1).front()); break;
    case QuboFormat::qbsolv: qubo = detail::parse_qbsolv(in, source); break;
    case QuboFormat::coo: qubo = detail::parse_coo(in, source); break;
    default: detail::fail("parse_qubo", "unknown format");
  }
  // Each number is finite, their sum need not be: refused here, not by the first solve or write
  detail::require_bounded_sum(qubo, source);
  return qubo;
}

// parse_qubo on the file at `path`; std::runtime_error when it cannot be opened or read.
inline Qubo read_qubo(const std::string& path, const QuboReadOptions& options = {}) {
  std::ifstream in = detail::open_for_reading(path);
  return parse_qubo(in, path, options);
}

// Writes `qubo` in `format` (orlib as one problem); parse_qubo reads back the same coefficients
// (17 significant digits; zero coefficients are left out). The formats have no constant term:
// std::invalid_argument when qubo.offset != 0, and none records the sense.
inline void write_qubo(std::ostream& out, const Qubo& qubo, QuboFormat format) {
  validate_qubo(qubo);
  detail::require(qubo.offset == 0, "write_qubo", "the ", to_string(format),
                  " format has no constant term, and the problem's offset is ", qubo.offset);
  const Index n = qubo.variable_count;
  std::vector<QuboCoupling> couplings;
  for (QuboCoupling c : qubo.couplings) {
    if (c.weight == 0) continue;
    if (c.i > c.j) std::swap(c.i, c.j);
    couplings.push_back(c);
  }
  std::sort(couplings.begin(), couplings.end(),
            [](const QuboCoupling& a, const QuboCoupling& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  std::size_t nonzero_linear = 0;
  for (const double a : qubo.linear) nonzero_linear += a != 0;
  const bool matrix = format == QuboFormat::orlib || format == QuboFormat::mqlib;
  const long long base = matrix ? 1 : 0;
  std::ostringstream text;
  text.precision(17);
  if (format == QuboFormat::orlib) text << "1\n";
  if (matrix) text << n << ' ' << nonzero_linear + couplings.size() << '\n';
  if (format == QuboFormat::qbsolv)
    text << "c written by kspin: f = sum_i a_i x_i + sum_{i<j} w_ij x_i x_j\np qubo 0 " << n << ' ' << nonzero_linear
         << ' ' << couplings.size() << '\n';
  if (format == QuboFormat::coo) text << "# vartype=BINARY\n";
  for (Index i = 0; i < n; ++i)
    if (qubo.linear[i] != 0) text << i + base << ' ' << i + base << ' ' << qubo.linear[i] << '\n';
  for (const QuboCoupling& c : couplings)
    text << c.i + base << ' ' << c.j + base << ' ' << (matrix ? 0.5 * c.weight : c.weight) << '\n';
  // A COO file's variable count is its largest id + 1: a zero entry keeps the last variable.
  const bool last_variable_written =
      qubo.linear[n - 1] != 0 ||
      std::any_of(couplings.begin(), couplings.end(), [&](const QuboCoupling& c) { return c.j == n - 1; });
  if (format == QuboFormat::coo && !last_variable_written) text << n - 1 << ' ' << n - 1 << " 0\n";
  out << text.str();
}

// write_qubo into the file at `path` (replaced if it exists); std::runtime_error on failure.
inline void write_qubo_file(const std::string& path, const Qubo& qubo, QuboFormat format) {
  std::ostringstream text;
  write_qubo(text, qubo, format);
  detail::write_text_file(path, text.str());
}

// ---------------------------------------------------------------- solutions
// Reads exactly `variable_count` values, each 0 or 1, separated by whitespace or new lines; '#'
// starts a comment.
inline Assignment parse_assignment(std::istream& in, std::string_view source, Index variable_count) {
  detail::require(variable_count >= 1, "parse_assignment", "variable_count must be >= 1");
  return detail::parse_value_list<std::uint8_t>(
      in, source, variable_count, {0, 1, false, "a value must be 0 or 1", "values", "the problem", "variables"});
}

inline Assignment read_assignment(const std::string& path, Index variable_count) {
  std::ifstream in = detail::open_for_reading(path);
  return parse_assignment(in, path, variable_count);
}

// One value, 0 or 1, per line in variable order.
inline void write_assignment_file(const std::string& path, const Assignment& x) {
  std::string text;
  text.reserve(2 * x.size());
  for (const std::uint8_t value : x) text += value ? "1\n" : "0\n";
  detail::write_text_file(path, text);
}

}  // namespace kspin::maxcut
