// kspin/maxcut/graph_io.hpp - reading Max-Cut instances (the Gset format and plain edge lists)
// and partition files, with errors that name the file and the line.
//
// Errors follow kspin/core/error.hpp: malformed content is bad input (std::invalid_argument,
// "kspin: <file>:<line>: ..."); a file that cannot be opened, read or written is an I/O failure
// (std::runtime_error, "kspin: <file>: cannot open ..." / "read error ..." / "write error").
#pragma once

#include "kspin/core/graph.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/core/types.hpp"
#include "kspin/maxcut/common.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::maxcut {

// An undirected weighted graph with 0-based vertex ids. Vertices without edges are allowed.
struct Graph {
  Index vertex_count = 0;
  std::vector<WeightedEdge> edges;
};

enum class GraphFormat {
  gset,       // first line "n m", then exactly m lines "i j w" with 1-based ids (Gset, rudy)
  edge_list,  // lines "i j" or "i j w" (weight 1 when omitted); '#' or '%' starts a comment
};

struct GraphReadOptions {
  GraphFormat format = GraphFormat::gset;
  // Edge lists only: ids are 0-based (0) or 1-based (1).
  int index_base = 1;
  // Edge lists only: the number of vertices, so that isolated vertices with the largest ids
  // exist; 0 (the default) means the largest id seen.
  Index vertex_count = 0;

  void validate() const {
    detail::require(index_base == 0 || index_base == 1, "GraphReadOptions",
                    "index_base must be 0 or 1, got ", index_base);
    detail::require(vertex_count >= 0, "GraphReadOptions", "vertex_count must be >= 0 (0: the largest id)");
  }
};

namespace detail {

// Splits a line into whitespace-separated tokens; text after '#' or '%' is a comment when
// `comments` is set. Returns the number of tokens, at most `capacity` stored (the count goes on).
inline std::size_t split_tokens(std::string_view line, bool comments, std::string_view* tokens, std::size_t capacity) {
  std::size_t count = 0, i = 0;
  while (i < line.size()) {
    const char c = line[i];
    if (comments && (c == '#' || c == '%')) break;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r' && line[j] != '\f' &&
           line[j] != '\v' && !(comments && (line[j] == '#' || line[j] == '%')))
      ++j;
    if (count < capacity) tokens[count] = line.substr(i, j - i);
    ++count;
    i = j;
  }
  return count;
}

// Parses the whole token as an integer in [low, high]; false when it is not one.
inline bool parse_integer_token(std::string_view token, long long low, long long high, long long& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  return error == std::errc() && end == last && value >= low && value <= high;
}

// Parses the whole token as a finite real number.
inline bool parse_real_token(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  return error == std::errc() && end == last && std::isfinite(value);
}


// Rejects the second and later copies of a pair (in either orientation), naming both lines;
// `ends(item)` gives the item's (min, max) ids, `what` names it ("edge"; "pair" for a QUBO).
template <class Item, class Ends>
void reject_duplicate_pairs(std::string_view source, const std::vector<Item>& items, const std::vector<std::size_t>& lines,
                            std::string_view what, Ends&& ends) {
  std::vector<std::size_t> order(items.size());
  for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return ends(items[a]) != ends(items[b]) ? ends(items[a]) < ends(items[b]) : a < b;
  });
  for (std::size_t r = 1; r < order.size(); ++r) {
    if (ends(items[order[r]]) == ends(items[order[r - 1]])) {
      fail_at(source, lines[order[r]], "duplicate ", what, ": it repeats the ", what, " of line ", lines[order[r - 1]]);
    }
  }
}

inline void reject_duplicate_edges(std::string_view source, const std::vector<WeightedEdge>& edges,
                                   const std::vector<std::size_t>& lines) {
  reject_duplicate_pairs(source, edges, lines, "edge",
                         [](const WeightedEdge& e) { return std::pair(std::min(e.u, e.v), std::max(e.u, e.v)); });
}

constexpr long long max_vertex_count = std::numeric_limits<int>::max() - 1;  // sparse indices are int

}  // namespace detail

// Reads a graph from `in`; `source` names it in error messages ("G14.txt:17: ...").
// Throws std::invalid_argument for a bad header, too few or too many edge lines, a token that is
// not a number, an id out of range, a self-loop, a duplicate edge or a NaN/Inf weight.
inline Graph parse_graph(std::istream& in, std::string_view source, const GraphReadOptions& options = {}) {
  options.validate();
  Graph graph;
  std::vector<std::size_t> edge_lines;
  std::string line;
  std::size_t line_number = 0;
  std::string_view tokens[3];
  const bool gset = options.format == GraphFormat::gset;
  long long declared_edges = -1;
  long long largest_id = -1;
  const long long base = gset ? 1 : options.index_base;
  while (std::getline(in, line)) {
    ++line_number;
    const std::size_t count = detail::split_tokens(line, !gset, tokens, 3);
    if (count == 0) continue;  // blank line
    if (gset && declared_edges < 0) {
      long long n = 0, m = 0;
      if (count != 2) detail::fail_at(source, line_number, "the header must be \"n m\" (2 numbers), found ", count, " tokens");
      if (!detail::parse_integer_token(tokens[0], 1, detail::max_vertex_count, n))
        detail::fail_at(source, line_number, "the vertex count n must be an integer in [1, ",
                        detail::max_vertex_count, "], got ", detail::quoted_excerpt(tokens[0]));
      if (!detail::parse_integer_token(tokens[1], 0, std::numeric_limits<long long>::max(), m))
        detail::fail_at(source, line_number, "the edge count m must be an integer >= 0, got ", detail::quoted_excerpt(tokens[1]));
      if (n < 2 ? m > 0 : m > n * (n - 1) / 2)
        detail::fail_at(source, line_number, "m = ", m, " edges cannot fit a simple graph on n = ", n, " vertices");
      graph.vertex_count = static_cast<Index>(n);
      declared_edges = m;
      // The header alone reserves at most 2^16 edges (1.5 MB): a short file that declares many
      // edges must not allocate for them; a long one grows the list as it reads.
      graph.edges.reserve(static_cast<std::size_t>(std::min<long long>(m, 1 << 16)));
      continue;
    }
    if (gset && static_cast<long long>(graph.edges.size()) == declared_edges)
      detail::fail_at(source, line_number, "more edge lines than the m = ", declared_edges, " of the header");
    if (count != 2 && count != 3)
      detail::fail_at(source, line_number, "an edge line must be \"i j w\"", gset ? "" : " or \"i j\"", ", found ",
                      count, " tokens");
    if (gset && count != 3) detail::fail_at(source, line_number, "an edge line must be \"i j w\", found 2 tokens");
    const long long id_limit = gset ? static_cast<long long>(graph.vertex_count)
                                    : (options.vertex_count > 0 ? static_cast<long long>(options.vertex_count) - 1 + base
                                                                : detail::max_vertex_count - 1 + base);
    long long ids[2];
    for (int t = 0; t < 2; ++t) {
      if (!detail::parse_integer_token(tokens[t], std::numeric_limits<long long>::min(),
                                       std::numeric_limits<long long>::max(), ids[t]))
        detail::fail_at(source, line_number, "vertex id ", detail::quoted_excerpt(tokens[t]), " is not an integer");
      if (ids[t] < base || ids[t] > id_limit)
        detail::fail_at(source, line_number, "vertex id ", ids[t], " is outside [", base, ", ", id_limit, "]");
    }
    double weight = 1.0;
    if (count == 3 && !detail::parse_real_token(tokens[2], weight))
      detail::fail_at(source, line_number, "weight ", detail::quoted_excerpt(tokens[2]), " is not a finite number");
    if (ids[0] == ids[1]) detail::fail_at(source, line_number, "self-loop on vertex ", ids[0]);
    largest_id = std::max({largest_id, ids[0] - base, ids[1] - base});
    graph.edges.push_back({static_cast<Index>(ids[0] - base), static_cast<Index>(ids[1] - base), weight});
    edge_lines.push_back(line_number);
  }
  if (in.bad()) detail::fail_io(source, "read error after line ", line_number);
  if (gset) {
    if (declared_edges < 0) detail::fail(source, "empty file: no \"n m\" header");
    if (static_cast<long long>(graph.edges.size()) < declared_edges)
      detail::fail_at(source, line_number, "the file ends after ", graph.edges.size(), " of the m = ", declared_edges,
                      " edges of the header");
  } else {
    graph.vertex_count = options.vertex_count > 0 ? options.vertex_count : static_cast<Index>(largest_id + 1);
    if (graph.vertex_count < 1) detail::fail(source, "no edges and no vertex count: the graph is empty");
  }
  detail::reject_duplicate_edges(source, graph.edges, edge_lines);
  return graph;
}

namespace detail {
// Opens `path` for reading; std::runtime_error when it cannot (a directory opens as an empty
// stream on POSIX, so it is refused by name).
inline std::ifstream open_for_reading(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) fail_io(path, "cannot open the file for reading: it is a directory");
  std::ifstream in(path);
  if (!in) fail_io(path, "cannot open the file for reading");
  return in;
}
}  // namespace detail

// parse_graph on the file at `path`; std::runtime_error when it cannot be opened or read.
inline Graph read_graph(const std::string& path, const GraphReadOptions& options = {}) {
  std::ifstream in = detail::open_for_reading(path);
  return parse_graph(in, path, options);
}

// Writes the Gset format (1-based ids); parse_graph reads it back exactly (weights with 17
// significant digits).
inline void write_gset(std::ostream& out, const Graph& graph) {
  out << graph.vertex_count << ' ' << graph.edges.size() << '\n';
  const auto precision = out.precision(17);
  for (const WeightedEdge& e : graph.edges) out << e.u + 1 << ' ' << e.v + 1 << ' ' << e.weight << '\n';
  out.precision(precision);
}

// ---------------------------------------------------------------- partitions
// A partition as spins x_i in {-1, +1}, in vertex order.
using Spins = std::vector<std::int8_t>;

namespace detail {

// What a file of one small integer per item holds: a partition (spins) or a 0/1 assignment.
struct ValueListRule {
  long long low = 0, high = 0;
  bool refuse_zero = false;
  const char* value_rule;   // "a spin must be -1 or +1"
  const char* items;        // "spins": what the file lists
  const char* owner;        // "the graph"
  const char* owner_items;  // "vertices": what the owner has `count` of
};

// Reads exactly `count` integers, as `rule` says, separated by whitespace or new lines; '#'
// starts a comment.
template <class Value>
std::vector<Value> parse_value_list(std::istream& in, std::string_view source, Index count, const ValueListRule& rule) {
  std::vector<Value> values;
  values.reserve(static_cast<std::size_t>(count));
  std::string line;
  std::size_t line_number = 0;
  std::vector<std::string_view> tokens;
  while (std::getline(in, line)) {
    ++line_number;
    tokens.resize(split_tokens(line, true, nullptr, 0));
    split_tokens(line, true, tokens.data(), tokens.size());
    for (const std::string_view token : tokens) {
      long long value = 0;
      if (!parse_integer_token(token, rule.low, rule.high, value) || (rule.refuse_zero && value == 0))
        fail_at(source, line_number, rule.value_rule, ", got ", quoted_excerpt(token));
      if (static_cast<Index>(values.size()) == count)
        fail_at(source, line_number, "more than the ", count, " ", rule.owner_items, " of ", rule.owner);
      values.push_back(static_cast<Value>(value));
    }
  }
  if (in.bad()) fail_io(source, "read error after line ", line_number);
  if (static_cast<Index>(values.size()) != count)
    fail(source, "has ", values.size(), " ", rule.items, ", ", rule.owner, " has ", count, " ", rule.owner_items);
  return values;
}

}  // namespace detail

// Reads exactly `vertex_count` values, each -1 or +1 (or 1), separated by whitespace or new lines;
// '#' starts a comment.
inline Spins parse_partition(std::istream& in, std::string_view source, Index vertex_count) {
  detail::require(vertex_count >= 1, "parse_partition", "vertex_count must be >= 1");
  return detail::parse_value_list<std::int8_t>(
      in, source, vertex_count, {-1, 1, true, "a spin must be -1 or +1", "spins", "the graph", "vertices"});
}

// parse_partition on the file at `path`; std::runtime_error when it cannot be opened or read.
inline Spins read_partition(const std::string& path, Index vertex_count) {
  std::ifstream in = detail::open_for_reading(path);
  return parse_partition(in, path, vertex_count);
}

// One spin per line, in vertex order.
inline void write_partition(std::ostream& out, const Spins& spins) {
  for (const std::int8_t s : spins) out << (s > 0 ? "1\n" : "-1\n");
}

// write_partition into the file at `path` (replaced atomically if it exists: write_text_file);
// std::runtime_error when it cannot be opened (e.g. its folder does not exist) or the write
// fails (e.g. the disk is full).
inline void write_partition_file(const std::string& path, const Spins& spins) {
  std::ostringstream out;
  write_partition(out, spins);
  detail::write_text_file(path, out.str());
}

}  // namespace kspin::maxcut
