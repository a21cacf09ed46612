// kspin/tnco/einsum.hpp - networks as opt_einsum's einsum equations with shapes: the first
// non-empty line is the equation, then the shapes (see parse_einsum for the layout); symbols
// follow opt_einsum's get_symbol. Errors as in formats.hpp.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/literal.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/text_scan.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace kspin::tnco {

// opt_einsum's get_symbol(i): a-z, A-Z for i < 52, then the code point i + 140 (from U+00C0),
// and from i = 55296 on the code point i + 2048 (past the surrogates), as UTF-8. Throws
// std::invalid_argument for the ids whose symbol opt_einsum would put in the surrogate range
// (55156..55295: no UTF-8 form) and for ids past U+10FFFF.
inline std::string einsum_symbol(Index i) {
  static constexpr std::string_view letters = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  detail::require(i >= 0, "einsum_symbol", "index ", i, " is negative");
  if (i < 52) return std::string(1, letters[static_cast<std::size_t>(i)]);
  const long long code = i >= 55296 ? i + 2048 : i + 140;
  detail::require(code < 0xD800 || code > 0xDFFF, "einsum_symbol", "index ", i,
                  " has a surrogate code point in opt_einsum's convention (no UTF-8 form)");
  detail::require(code <= 0x10FFFF, "einsum_symbol", "index ", i, " is past the last Unicode code point");
  std::string out;
  detail::append_utf8(out, static_cast<char32_t>(code));
  return out;
}

namespace detail {
// The network of an einsum equation (see parse_einsum), its dimensions still 0.
inline Network einsum_network(std::string_view equation, std::string_view source, std::size_t equation_line) {
  // The equation: terms of code points.
  std::vector<std::vector<std::string>> terms(1);
  std::vector<std::string> output;
  bool explicit_output = false;
  for (std::size_t p = 0; p < equation.size();) {
    const char c = equation[p];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++p;
      continue;
    }
    if (c == '-' || c == '>') {
      if (explicit_output || equation.substr(p, 2) != "->")
        detail::fail_at(source, equation_line, "the equation may hold one '->' and no other '-' or '>'");
      explicit_output = true;
      p += 2;
      continue;
    }
    if (c == ',') {
      if (explicit_output) detail::fail_at(source, equation_line, "a ',' after '->' (the output is one term)");
      terms.emplace_back();
      ++p;
      continue;
    }
    if (c == '.') detail::fail_at(source, equation_line, "ellipses ('...', broadcasting) are not supported");
    const std::size_t start = p;
    char32_t code = 0;
    if (!detail::next_code_point(equation, p, code))
      detail::fail_at(source, equation_line, "invalid UTF-8 in the equation at byte ", start + 1);
    std::string symbol(equation.substr(start, p - start));
    (explicit_output ? output : terms.back()).push_back(std::move(symbol));
  }

  Network network;
  std::unordered_map<std::string, Index> id_of;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    std::vector<Index> tensor;
    for (const std::string& symbol : terms[t]) {
      auto [it, inserted] = id_of.emplace(symbol, network.index_count());
      if (inserted) {
        network.index_names.push_back(symbol);
        network.dimensions.push_back(0);
      }
      if (std::find(tensor.begin(), tensor.end(), it->second) != tensor.end())
        detail::fail_at(source, equation_line, "term ", t, " repeats index '", symbol,
                        "' (a trace; sum it out first)");
      tensor.push_back(it->second);
    }
    network.tensors.push_back(std::move(tensor));
  }
  if (explicit_output) {
    for (const std::string& symbol : output) {
      const auto it = id_of.find(symbol);
      if (it == id_of.end()) detail::fail_at(source, equation_line, "output index '", symbol, "' is on no input term");
      if (std::find(network.output.begin(), network.output.end(), it->second) != network.output.end())
        detail::fail_at(source, equation_line, "the output repeats index '", symbol, "'");
      network.output.push_back(it->second);
    }
  } else {
    const std::vector<Index> uses = index_multiplicity(network);
    std::vector<std::pair<std::u32string, Index>> once;
    for (Index i = 0; i < network.index_count(); ++i) {
      if (uses[static_cast<std::size_t>(i)] != 1) continue;
      std::size_t p = 0;
      char32_t code = 0;
      detail::next_code_point(network.index_names[static_cast<std::size_t>(i)], p, code);
      once.emplace_back(std::u32string(1, code), i);
    }
    std::sort(once.begin(), once.end());
    for (const auto& [code, i] : once) network.output.push_back(i);
  }
  return network;
}

// Gives `network` (from einsum_network) the dimensions of `shapes`, one per term; shape_lines[t]
// is where shape t was read (for errors).
inline void apply_einsum_shapes(Network& network, const std::vector<std::vector<long long>>& shapes,
                                const std::vector<std::size_t>& shape_lines, std::size_t equation_line,
                                std::string_view source) {
  const std::size_t term_count = network.tensors.size();
  std::vector<Index> first_term(network.dimensions.size(), -1);  // per index: the term that first carries it
  for (std::size_t t = 0; t < term_count; ++t)
    for (const Index i : network.tensors[t])
      if (first_term[static_cast<std::size_t>(i)] < 0) first_term[static_cast<std::size_t>(i)] = static_cast<Index>(t);
  if (shapes.size() != term_count)
    detail::fail_at(source, shapes.size() > term_count ? shape_lines[term_count]
                                                         : (shape_lines.empty() ? equation_line : shape_lines.back()),
                    "the equation has ", term_count, " terms but ", shapes.size(), " shapes are given");
  for (std::size_t t = 0; t < term_count; ++t) {
    const std::vector<Index>& tensor = network.tensors[t];
    if (shapes[t].size() != tensor.size())
      detail::fail_at(source, shape_lines[t], "the shape of term ", t, " has ", shapes[t].size(),
                      " dimensions, its subscripts ", tensor.size());
    for (std::size_t k = 0; k < tensor.size(); ++k) {
      const long long d = shapes[t][k];
      const std::string& name = network.index_names[static_cast<std::size_t>(tensor[k])];
      if (d < 1) detail::fail_at(source, shape_lines[t], "index '", name, "' of term ", t, " has dimension ", d, " (must be >= 1)");
      std::int64_t& known = network.dimensions[static_cast<std::size_t>(tensor[k])];
      if (known != 0 && known != d)
        detail::fail_at(source, shape_lines[t], "index '", name, "' has dimension ", d, " in term ", t, " but ", known,
                        " in term ", first_term[static_cast<std::size_t>(tensor[k])]);
      known = d;
    }
  }
  validate(network, source);
}
}  // namespace detail


// Reads an einsum equation with its shapes, as opt_einsum.contract_path(eq, *shapes,
// shapes=True) takes them:
//   line 1 (the first non-empty one): the equation, "ab,bc->ac"; spaces are ignored; without
//       "->" the output is every index that appears once, sorted by code point (numpy's rule);
//       an index is any one UTF-8 code point other than ',', '-', '>', '.' and white space;
//   then the shapes, either one Python/JSON list on the following lines,
//       [(2, 3), (3, 4)]   or   [[2, 3], [3, 4]]
//   or one shape per line: "2 3", "2, 3", "(2, 3)" or "[2, 3]", "()" for a scalar term.
// Index ids follow the first appearance in the inputs; index_names are the symbols. An index on
// three or more terms is a hyperedge. Throws std::invalid_argument ("<source>:<line>: ...") for a
// malformed equation, "...", a repeated index within one term (a trace), an output index that is
// on no input or repeated, a shape count or rank that does not match, a dimension < 1, or one
// index given two dimensions.
inline Network parse_einsum(std::string_view text, std::string_view source = "einsum") {
  // Split into lines; the equation is the first non-blank one.
  std::size_t position = 0, line = 0, equation_line = 0;
  std::string_view equation;
  while (position < text.size() || line == 0) {
    const std::size_t end = std::min(text.find('\n', position), text.size());
    ++line;
    const std::string_view current = text.substr(position, end - position);
    position = end + 1;
    if (current.find_first_not_of(" \t\r\f\v") != std::string_view::npos) {
      equation = current;
      equation_line = line;
      break;
    }
    if (end >= text.size()) break;
  }
  if (equation_line == 0) detail::fail_at(source, std::max<std::size_t>(line, 1), "no einsum equation (the text is empty)");
  const std::string_view rest = position < text.size() ? text.substr(position) : std::string_view{};

  Network network = detail::einsum_network(equation, source, equation_line);

  // The shapes.
  std::vector<std::vector<long long>> shapes;
  std::vector<std::size_t> shape_lines;
  const std::size_t first = rest.find_first_not_of(" \t\r\n\f\v");
  bool one_list = false;
  if (first != std::string_view::npos && rest[first] == '[') {
    const std::size_t next = rest.find_first_not_of(" \t\r\n\f\v", first + 1);
    one_list = next != std::string_view::npos && (rest[next] == '[' || rest[next] == '(' || rest[next] == ']');
  }
  const auto add_shape = [&](const detail::LiteralNode& node) {
    std::vector<long long> shape;
    for (const detail::LiteralNode& d : node.items) {
      if (d.is_sequence) detail::fail_at(source, d.line, "a shape holds integers, found a nested list");
      shape.push_back(d.value);
    }
    shapes.push_back(std::move(shape));
    shape_lines.push_back(node.line);
  };
  if (one_list) {
    const detail::LiteralNode list = detail::parse_literal(rest, source, equation_line + 1);
    for (const detail::LiteralNode& shape : list.items) {
      if (!shape.is_sequence) detail::fail_at(source, shape.line, "each shape must be a list or tuple, found ", shape.value);
      add_shape(shape);
    }
  } else {
    std::size_t p = 0, shape_line = equation_line;
    while (p < rest.size()) {
      const std::size_t end = std::min(rest.find('\n', p), rest.size());
      ++shape_line;
      std::string_view current = rest.substr(p, end - p);
      p = end + 1;
      const std::size_t start = current.find_first_not_of(" \t\r\f\v");
      if (start == std::string_view::npos) continue;
      current.remove_prefix(start);
      if (current[0] == '(' || current[0] == '[') {
        const detail::LiteralNode node = detail::parse_literal(current, source, shape_line);
        add_shape(node);
      } else {
        std::string replaced(current);
        std::replace(replaced.begin(), replaced.end(), ',', ' ');
        detail::LiteralNode node;
        node.is_sequence = true;
        node.line = shape_line;
        std::istringstream tokens(replaced);
        std::string token;
        while (tokens >> token) {
          detail::LiteralNode d = detail::parse_literal(token, source, shape_line);
          if (d.is_sequence) detail::fail_at(source, shape_line, "a malformed shape ", detail::quoted_excerpt(current));
          node.items.push_back(d);
        }
        add_shape(node);
      }
    }
  }
  detail::apply_einsum_shapes(network, shapes, shape_lines, equation_line, source);
  return network;
}

// The same from the equation and the shapes apart, as opt_einsum.contract_path(eq, *shapes,
// shapes=True) takes them: parse_einsum("ab,bc->ac", {{2, 3}, {3, 4}}). Errors name the source
// "einsum" (line 1, the equation) and the term at fault.
inline Network parse_einsum(std::string_view equation, const std::vector<std::vector<long long>>& shapes) {
  constexpr std::string_view source = "einsum";
  detail::require(equation.find('\n') == std::string_view::npos, source, "the equation is one line");
  Network network = detail::einsum_network(equation, source, 1);
  detail::apply_einsum_shapes(network, shapes, std::vector<std::size_t>(shapes.size(), 1), 1, source);
  return network;
}

inline Network read_einsum_file(const std::filesystem::path& path) {
  return parse_einsum(detail::read_text_file(path), path.string());
}

// The equation with opt_einsum's symbols (einsum_symbol(index id); index_names are not used),
// always with an explicit "->", then the shapes as one Python list of tuples:
//   ab,bc->ac
//   [(2, 3), (3, 4)]
inline std::string format_einsum(const Network& network) {
  validate(network, "format_einsum");
  std::string out;
  for (std::size_t t = 0; t < network.tensors.size(); ++t) {
    if (t > 0) out += ',';
    for (const Index i : network.tensors[t]) out += einsum_symbol(i);
  }
  out += "->";
  for (const Index i : network.output) out += einsum_symbol(i);
  out += "\n[";
  for (std::size_t t = 0; t < network.tensors.size(); ++t) {
    if (t > 0) out += ", ";
    out += '(';
    const std::vector<Index>& tensor = network.tensors[t];
    for (std::size_t k = 0; k < tensor.size(); ++k) {
      if (k > 0) out += ", ";
      out += std::to_string(network.dimensions[static_cast<std::size_t>(tensor[k])]);
    }
    if (tensor.size() == 1) out += ',';
    out += ')';
  }
  out += "]\n";
  return out;
}

inline void write_einsum_file(const std::filesystem::path& path, const Network& network) {
  detail::write_text_file(path, format_einsum(network));
}

}  // namespace kspin::tnco
