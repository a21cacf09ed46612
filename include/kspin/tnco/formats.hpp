// kspin/tnco/formats.hpp - networks and paths in the formats other tools exchange, and the
// tensor train and ring of the paper's Table 10.
//
//   einsum (opt_einsum):  the first non-empty line is the equation, then the shapes; see
//                         parse_einsum for the layout. Symbols follow opt_einsum's get_symbol.
//   cotengra JSON:        {"inputs": [...], "output": [...], "size_dict": {...}}.
//   RLSolver lists:       a Python list of lists, row i = the tensors adjacent to tensor i; each
//                         adjacent pair is one index (of dimension 2 by default); closed.
//   paths:                one list of pairs, [[0, 1], [2, 0], ...] (JSON and a Python literal
//                         opt_einsum takes as optimize=); reading also takes [(0, 1), (2, 0)].
//
// Every reader takes the text and a `source` that names it in errors; a read_*_file wrapper
// reads a file and names it. Malformed text is bad input (std::invalid_argument,
// "kspin: <source>:<line>: <what>"); a file that cannot be opened, read or written is an I/O
// failure (std::runtime_error, "kspin: <file>: cannot open ..."), as in kspin/core/error.hpp.
#pragma once

#include "kspin/core/json.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace kspin::tnco {

namespace detail {

inline std::string shortened(std::string_view text) {
  std::string out = "'";
  out.append(text.substr(0, 40));
  if (text.size() > 40) out += "...";
  out += "'";
  return out;
}

inline void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// Decodes the UTF-8 code point at text[position] and moves position past it; false (position
// unchanged) for a malformed sequence: a stray continuation byte, a truncated sequence, an
// overlong form, a surrogate or a value above U+10FFFF.
inline bool next_code_point(std::string_view text, std::size_t& position, char32_t& c) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(position);
  std::size_t length = 0;
  char32_t value = 0, minimum = 0;
  if (lead < 0x80) {
    c = lead;
    ++position;
    return true;
  } else if ((lead & 0xE0) == 0xC0) {
    length = 2, value = lead & 0x1F, minimum = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, value = lead & 0x0F, minimum = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, value = lead & 0x07, minimum = 0x10000;
  } else {
    return false;
  }
  if (position + length > text.size()) return false;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(position + k) & 0xC0) != 0x80) return false;
    value = (value << 6) | (byte(position + k) & 0x3F);
  }
  if (value < minimum || value > 0x10FFFF || (value >= 0xD800 && value <= 0xDFFF)) return false;
  c = value;
  position += length;
  return true;
}

// A nested Python / JSON literal of integers: [1, 2], (3, 4), [(0, 1), (2, 0)], [[1], []].
struct LiteralNode {
  bool is_sequence = false;
  long long value = 0;
  std::vector<LiteralNode> items;
  std::size_t line = 1;
};

// Parses such literals from a text, tracking the line; '#' starts a comment (Python).
class LiteralParser {
 public:
  LiteralParser(std::string_view text, std::string_view source, std::size_t first_line = 1)
      : text_(text), source_(source), line_(first_line) {}

  LiteralNode parse_one() {
    skip_space();
    LiteralNode node = parse_value(0);
    skip_space();
    if (position_ < text_.size())
      fail_at(source_, line_, "unexpected ", shortened(text_.substr(position_, 20)), " after the list");
    return node;
  }

 private:
  void skip_space() {
    while (position_ < text_.size()) {
      const char c = text_[position_];
      if (c == '\n') {
        ++line_;
      } else if (c == '#') {
        while (position_ < text_.size() && text_[position_] != '\n') ++position_;
        continue;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
        return;
      }
      ++position_;
    }
  }

  LiteralNode parse_value(int depth) {
    if (depth > 64) fail_at(source_, line_, "lists nested more than 64 deep");
    if (position_ == text_.size()) fail_at(source_, line_, "the text ends where a number or a list was expected");
    LiteralNode node;
    node.line = line_;
    const char c = text_[position_];
    if (c == '[' || c == '(') {
      const char close = c == '[' ? ']' : ')';
      node.is_sequence = true;
      ++position_;
      while (true) {
        skip_space();
        if (position_ == text_.size()) fail_at(source_, line_, "the text ends inside a list (a missing '", std::string(1, close), "')");
        if (text_[position_] == close) {
          ++position_;
          return node;
        }
        node.items.push_back(parse_value(depth + 1));
        skip_space();
        if (position_ == text_.size()) fail_at(source_, line_, "the text ends inside a list (a missing '", std::string(1, close), "')");
        if (text_[position_] == ',') {
          ++position_;
        } else if (text_[position_] != close) {
          fail_at(source_, line_, "expected ',' or '", std::string(1, close), "', found ",
                  shortened(text_.substr(position_, 20)));
        }
      }
    }
    std::size_t end = position_;
    if (end < text_.size() && (text_[end] == '-' || text_[end] == '+')) ++end;
    while (end < text_.size() && text_[end] >= '0' && text_[end] <= '9') ++end;
    const std::string_view token = text_.substr(position_, end - position_);
    const char* first = token.data() + (token.starts_with('+') ? 1 : 0);
    const auto [stop, error] = std::from_chars(first, token.data() + token.size(), node.value);
    if (token.empty() || stop != token.data() + token.size() || error != std::errc()) {
      std::size_t word = position_;
      while (word < text_.size() && text_[word] != ',' && text_[word] != ']' && text_[word] != ')' &&
             text_[word] != ' ' && text_[word] != '\n')
        ++word;
      fail_at(source_, line_, "expected an integer or a list, found ",
              shortened(text_.substr(position_, std::max(word, position_ + 1) - position_)),
              error == std::errc::result_out_of_range ? " (out of range)" : "");
    }
    position_ = end;
    return node;
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t line_;
  std::size_t position_ = 0;
};

inline LiteralNode parse_literal(std::string_view text, std::string_view source, std::size_t first_line = 1) {
  return LiteralParser(text, source, first_line).parse_one();
}

// A JSON value with the line it starts on.
struct JsonValue {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  std::string text;  // a string's contents (UTF-8), or a number as written
  std::vector<JsonValue> items;
  std::vector<std::pair<std::string, JsonValue>> members;  // in file order, keys unique
  std::size_t line = 1;

  const JsonValue* find(std::string_view key) const {
    for (const auto& [name, value] : members)
      if (name == key) return &value;
    return nullptr;
  }
};

inline std::string_view json_kind_name(JsonValue::Kind kind) {
  switch (kind) {
    case JsonValue::Kind::null: return "null";
    case JsonValue::Kind::boolean: return "a boolean";
    case JsonValue::Kind::number: return "a number";
    case JsonValue::Kind::string: return "a string";
    case JsonValue::Kind::array: return "an array";
    case JsonValue::Kind::object: return "an object";
  }
  return "a value";
}

// RFC 8259 JSON: objects (duplicate keys refused), arrays, strings with every escape including
// \uXXXX and surrogate pairs, numbers, true, false, null; nothing after the value.
class JsonParser {
 public:
  JsonParser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  JsonValue parse_document() {
    if (text_.starts_with("\xEF\xBB\xBF")) position_ = 3;  // a UTF-8 byte-order mark
    skip_space();
    JsonValue value = parse_value(0);
    skip_space();
    if (position_ < text_.size()) fail_here("unexpected ", shortened(text_.substr(position_, 20)), " after the JSON value");
    return value;
  }

 private:
  template <class... Parts> [[noreturn]] void fail_here(const Parts&... parts) const { fail_at(source_, line_, parts...); }

  void skip_space() {
    while (position_ < text_.size()) {
      const char c = text_[position_];
      if (c == '\n') ++line_;
      else if (c != ' ' && c != '\t' && c != '\r') return;
      ++position_;
    }
  }

  bool consume(std::string_view word) {
    if (text_.substr(position_, word.size()) != word) return false;
    position_ += word.size();
    return true;
  }

  JsonValue parse_value(int depth) {
    if (depth > 256) fail_here("JSON nested more than 256 deep");
    if (position_ == text_.size()) fail_here("the text ends where a JSON value was expected");
    JsonValue value;
    value.line = line_;
    const char c = text_[position_];
    if (c == '{') {
      value.kind = JsonValue::Kind::object;
      ++position_;
      skip_space();
      if (consume("}")) return value;
      while (true) {
        skip_space();
        if (position_ == text_.size() || text_[position_] != '"') fail_here("expected a string key in the object");
        const std::size_t key_line = line_;
        std::string key = parse_string();
        if (value.find(key) != nullptr) fail_at(source_, key_line, "the object repeats the key \"", key, "\"");
        skip_space();
        if (!consume(":")) fail_here("expected ':' after the key \"", key, "\"");
        skip_space();
        JsonValue member = parse_value(depth + 1);
        value.members.emplace_back(std::move(key), std::move(member));
        skip_space();
        if (consume("}")) return value;
        if (!consume(",")) fail_here("expected ',' or '}' in the object");
      }
    }
    if (c == '[') {
      value.kind = JsonValue::Kind::array;
      ++position_;
      skip_space();
      if (consume("]")) return value;
      while (true) {
        skip_space();
        value.items.push_back(parse_value(depth + 1));
        skip_space();
        if (consume("]")) return value;
        if (!consume(",")) fail_here("expected ',' or ']' in the array");
      }
    }
    if (c == '"') {
      value.kind = JsonValue::Kind::string;
      value.text = parse_string();
      return value;
    }
    if (consume("true")) {
      value.kind = JsonValue::Kind::boolean;
      value.boolean = true;
      return value;
    }
    if (consume("false")) {
      value.kind = JsonValue::Kind::boolean;
      return value;
    }
    if (consume("null")) return value;
    if (c == '-' || (c >= '0' && c <= '9')) {
      value.kind = JsonValue::Kind::number;
      value.text = parse_number();
      return value;
    }
    fail_here("expected a JSON value, found ", shortened(text_.substr(position_, 20)));
  }

  // -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
  std::string parse_number() {
    const std::size_t start = position_;
    const auto digits = [&] {
      const std::size_t from = position_;
      while (position_ < text_.size() && text_[position_] >= '0' && text_[position_] <= '9') ++position_;
      return position_ - from;
    };
    if (text_[position_] == '-') ++position_;
    if (position_ < text_.size() && text_[position_] == '0') ++position_;
    else if (digits() == 0) fail_here("a malformed number");
    if (position_ < text_.size() && text_[position_] == '.') {
      ++position_;
      if (digits() == 0) fail_here("a malformed number (no digit after '.')");
    }
    if (position_ < text_.size() && (text_[position_] == 'e' || text_[position_] == 'E')) {
      ++position_;
      if (position_ < text_.size() && (text_[position_] == '+' || text_[position_] == '-')) ++position_;
      if (digits() == 0) fail_here("a malformed number (no digit in the exponent)");
    }
    return std::string(text_.substr(start, position_ - start));
  }

  unsigned hex4() {
    if (position_ + 4 > text_.size()) fail_here("a truncated \\u escape");
    unsigned value = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = text_[position_++];
      value <<= 4;
      if (h >= '0' && h <= '9') value |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f') value |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F') value |= static_cast<unsigned>(h - 'A' + 10);
      else fail_here("a \\u escape with a non-hex digit");
    }
    return value;
  }

  std::string parse_string() {
    ++position_;  // the opening quote
    std::string out;
    while (true) {
      if (position_ == text_.size()) fail_here("the text ends inside a string (a missing '\"')");
      const char c = text_[position_];
      if (c == '"') {
        ++position_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20)
        fail_here(c == '\n' ? "a line break inside a string" : "a control character inside a string (escape it)");
      if (c == '\\') {
        if (++position_ == text_.size()) fail_here("the text ends inside a string escape");
        const char e = text_[position_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            unsigned code = hex4();
            if (code >= 0xDC00 && code <= 0xDFFF) fail_here("a \\u escape with a lone low surrogate");
            if (code >= 0xD800 && code <= 0xDBFF) {
              if (!consume("\\u")) fail_here("a \\u escape with a high surrogate not followed by a low one");
              const unsigned low = hex4();
              if (low < 0xDC00 || low > 0xDFFF) fail_here("a \\u escape with a high surrogate not followed by a low one");
              code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            }
            append_utf8(out, static_cast<char32_t>(code));
            break;
          }
          default: fail_here("an unknown string escape '\\", std::string(1, e), "'");
        }
        continue;
      }
      std::size_t next = position_;
      char32_t code = 0;
      if (!next_code_point(text_, next, code)) fail_here("invalid UTF-8 inside a string");
      out.append(text_.substr(position_, next - position_));
      position_ = next;
    }
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t line_ = 1;
  std::size_t position_ = 0;
};

inline JsonValue parse_json(std::string_view text, std::string_view source) {
  return JsonParser(text, source).parse_document();
}

// The integer a JSON number or literal stands for, in [low, high]; `what` names it in errors.
inline long long json_integer(const JsonValue& value, std::string_view source, std::string_view what, long long low,
                              long long high) {
  if (value.kind != JsonValue::Kind::number)
    fail_at(source, value.line, what, " must be an integer, found ", json_kind_name(value.kind));
  long long result = 0;
  const auto [end, error] = std::from_chars(value.text.data(), value.text.data() + value.text.size(), result);
  if (error != std::errc() || end != value.text.data() + value.text.size())
    fail_at(source, value.line, what, " must be an integer, found ", value.text);
  if (result < low || result > high)
    fail_at(source, value.line, what, " is ", result, ", outside [", low, ", ", high, "]");
  return result;
}

inline bool valid_utf8(std::string_view text) {
  for (std::size_t p = 0; p < text.size();) {
    char32_t c = 0;
    if (!next_code_point(text, p, c)) return false;
  }
  return true;
}

// index_label(network, i), built without `"i" + std::to_string(i)` (GCC 12 warns falsely there).
inline std::string label_text(const Network& network, Index i) {
  if (!network.index_names.empty()) return network.index_names[static_cast<std::size_t>(i)];
  std::string label = "i";
  label += std::to_string(i);
  return label;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------- einsum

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
          if (d.is_sequence) detail::fail_at(source, shape_line, "a malformed shape ", detail::shortened(current));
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

// -------------------------------------------------------------------------------- cotengra JSON

// Reads cotengra's {"inputs": [...], "output": [...], "size_dict": {...}}:
//   inputs:    one entry per tensor, a list of index names (strings), or one string whose every
//              code point is a name ("abcd", as in quimb/cotengra's equation form);
//   output:    the same form (optional: absent means closed);
//   size_dict: every name -> its dimension (an integer >= 1).
// Other keys are ignored. Index ids follow the first appearance in the inputs; index_names
// keep the names. Throws std::invalid_argument ("<source>:<line>: ...") for malformed JSON, a
// missing or mistyped field, an empty name, a name repeated within one tensor (a trace), a name
// without a size, a size_dict entry no input uses, an output name on no input or repeated.
inline Network parse_cotengra_json(std::string_view text, std::string_view source = "cotengra JSON") {
  using detail::JsonValue;
  const JsonValue root = detail::parse_json(text, source);
  if (root.kind != JsonValue::Kind::object)
    detail::fail_at(source, root.line, "expected a JSON object with inputs, output and size_dict, found ",
                    detail::json_kind_name(root.kind));
  const JsonValue* inputs = root.find("inputs");
  const JsonValue* output = root.find("output");
  const JsonValue* sizes = root.find("size_dict");
  if (inputs == nullptr) detail::fail_at(source, root.line, "the object has no \"inputs\"");
  if (sizes == nullptr) detail::fail_at(source, root.line, "the object has no \"size_dict\"");
  if (inputs->kind != JsonValue::Kind::array)
    detail::fail_at(source, inputs->line, "\"inputs\" must be an array, found ", detail::json_kind_name(inputs->kind));
  if (sizes->kind != JsonValue::Kind::object)
    detail::fail_at(source, sizes->line, "\"size_dict\" must be an object, found ", detail::json_kind_name(sizes->kind));

  // The names of one term, with their lines.
  const auto names_of = [&](const JsonValue& term, std::string_view what) {
    std::vector<std::pair<std::string, std::size_t>> names;
    if (term.kind == JsonValue::Kind::string) {
      for (std::size_t p = 0; p < term.text.size();) {
        const std::size_t start = p;
        char32_t code = 0;
        detail::next_code_point(term.text, p, code);  // the JSON reader checked the UTF-8
        names.emplace_back(term.text.substr(start, p - start), term.line);
      }
    } else if (term.kind == JsonValue::Kind::array) {
      for (const JsonValue& name : term.items) {
        if (name.kind != JsonValue::Kind::string)
          detail::fail_at(source, name.line, what, " holds ", detail::json_kind_name(name.kind),
                          " where an index name (a string) was expected");
        if (name.text.empty()) detail::fail_at(source, name.line, what, " holds an empty index name");
        names.emplace_back(name.text, name.line);
      }
    } else {
      detail::fail_at(source, term.line, what, " must be a list of names or a string, found ",
                      detail::json_kind_name(term.kind));
    }
    return names;
  };

  Network network;
  std::unordered_map<std::string, Index> id_of;
  std::vector<std::size_t> first_line;
  for (std::size_t t = 0; t < inputs->items.size(); ++t) {
    const std::string what = "input " + std::to_string(t);
    std::vector<Index> tensor;
    for (auto& [name, name_line] : names_of(inputs->items[t], what)) {
      auto [it, inserted] = id_of.emplace(name, network.index_count());
      if (inserted) {
        network.index_names.push_back(name);
        network.dimensions.push_back(0);
        first_line.push_back(name_line);
      }
      if (std::find(tensor.begin(), tensor.end(), it->second) != tensor.end())
        detail::fail_at(source, name_line, what, " repeats index \"", name, "\" (a trace; sum it out first)");
      tensor.push_back(it->second);
    }
    network.tensors.push_back(std::move(tensor));
  }
  if (network.tensors.empty()) detail::fail_at(source, inputs->line, "\"inputs\" is empty (no tensors)");
  if (output != nullptr) {
    for (auto& [name, name_line] : names_of(*output, "\"output\"")) {
      const auto it = id_of.find(name);
      if (it == id_of.end()) detail::fail_at(source, name_line, "output index \"", name, "\" is on no input");
      if (std::find(network.output.begin(), network.output.end(), it->second) != network.output.end())
        detail::fail_at(source, name_line, "the output repeats index \"", name, "\"");
      network.output.push_back(it->second);
    }
  }
  for (const auto& [name, size] : sizes->members) {
    const auto it = id_of.find(name);
    if (it == id_of.end())
      detail::fail_at(source, size.line, "size_dict gives a size to \"", name, "\", which no input uses");
    network.dimensions[static_cast<std::size_t>(it->second)] = detail::json_integer(
        size, source, "the size of \"" + name + "\"", 1, std::numeric_limits<std::int64_t>::max());
  }
  for (Index i = 0; i < network.index_count(); ++i)
    if (network.dimensions[static_cast<std::size_t>(i)] == 0)
      detail::fail_at(source, first_line[static_cast<std::size_t>(i)], "index \"",
                      network.index_names[static_cast<std::size_t>(i)], "\" has no entry in size_dict");
  validate(network, source);
  return network;
}

inline Network read_cotengra_json_file(const std::filesystem::path& path) {
  return parse_cotengra_json(detail::read_text_file(path), path.string());
}

// Writes the cotengra form, one tensor per line, names from index_label (the index_names, or
// "i<id>"): parse_cotengra_json reads it back to the same network.
inline std::string format_cotengra_json(const Network& network) {
  validate(network, "format_cotengra_json");
  for (Index i = 0; i < network.index_count(); ++i)
    detail::require(detail::valid_utf8(detail::label_text(network, i)), "format_cotengra_json", "index ", i,
                    " has a name that is not valid UTF-8");
  const auto name_list = [&](const std::vector<Index>& indices) {
    std::string out = "[";
    for (std::size_t k = 0; k < indices.size(); ++k) {
      if (k > 0) out += ", ";
      json::append_string(out, detail::label_text(network, indices[k]));
    }
    out += ']';
    return out;
  };
  std::string out = "{\n  \"inputs\": [\n";
  for (std::size_t t = 0; t < network.tensors.size(); ++t) {
    out += "    " + name_list(network.tensors[t]);
    out += t + 1 < network.tensors.size() ? ",\n" : "\n";
  }
  out += "  ],\n  \"output\": " + name_list(network.output) + ",\n  \"size_dict\": {\n";
  for (Index i = 0; i < network.index_count(); ++i) {
    out += "    ";
    json::append_string(out, detail::label_text(network, i));
    out += ": " + std::to_string(network.dimensions[static_cast<std::size_t>(i)]);
    out += i + 1 < network.index_count() ? ",\n" : "\n";
  }
  out += "  }\n}\n";
  return out;
}

inline void write_cotengra_json_file(const std::filesystem::path& path, const Network& network) {
  detail::write_text_file(path, format_cotengra_json(network));
}

// ------------------------------------------------------------------------------ RLSolver lists

// Reads RLSolver's adjacency lists: a Python list of lists, row i = the ids of the tensors
// adjacent to tensor i, e.g. [[1, 2], [0], [0]]. Each adjacent pair {i, j} is one index of
// dimension `bond_dimension`, created in the order row i < j is met; tensor t carries its indices
// in the order of its row; no output (closed). Throws std::invalid_argument
// ("<source>:<line>: ...") for a malformed literal, no rows, an id outside [0, rows), a self-loop,
// a repeated neighbour, or an asymmetric pair (i lists j but j does not list i).
inline Network parse_rlsolver(std::string_view text, std::string_view source = "RLSolver list",
                              std::int64_t bond_dimension = 2) {
  detail::require(bond_dimension >= 1, "parse_rlsolver", "bond_dimension must be >= 1, got ", bond_dimension);
  const detail::LiteralNode root = detail::parse_literal(text, source);
  if (!root.is_sequence) detail::fail_at(source, root.line, "expected a list of lists, found the number ", root.value);
  const std::size_t n = root.items.size();
  if (n == 0) detail::fail_at(source, root.line, "the list is empty (no tensors)");
  std::vector<std::vector<Index>> rows(n);
  for (std::size_t i = 0; i < n; ++i) {
    const detail::LiteralNode& row = root.items[i];
    if (!row.is_sequence) detail::fail_at(source, row.line, "row ", i, " must be a list of ids, found ", row.value);
    for (const detail::LiteralNode& entry : row.items) {
      if (entry.is_sequence) detail::fail_at(source, entry.line, "row ", i, " holds a nested list where an id was expected");
      if (entry.value < 0 || entry.value >= static_cast<long long>(n))
        detail::fail_at(source, entry.line, "row ", i, " lists tensor ", entry.value, ", outside [0, ", n, ")");
      const Index j = static_cast<Index>(entry.value);
      if (j == static_cast<Index>(i)) detail::fail_at(source, entry.line, "row ", i, " lists itself (a self-loop)");
      if (std::find(rows[i].begin(), rows[i].end(), j) != rows[i].end())
        detail::fail_at(source, entry.line, "row ", i, " lists tensor ", j, " twice");
      rows[i].push_back(j);
    }
  }
  Network network;
  network.tensors.resize(n);
  std::map<std::pair<Index, Index>, Index> index_of;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < rows[i].size(); ++k) {
      const Index j = rows[i][k];
      const std::vector<Index>& back = rows[static_cast<std::size_t>(j)];
      if (std::find(back.begin(), back.end(), static_cast<Index>(i)) == back.end())
        detail::fail_at(source, root.items[i].items[k].line, "row ", i, " lists tensor ", j, " but row ", j,
                        " does not list ", i, " (the adjacency must be symmetric)");
      const std::pair<Index, Index> key(std::min<Index>(static_cast<Index>(i), j), std::max<Index>(static_cast<Index>(i), j));
      auto [it, inserted] = index_of.emplace(key, network.index_count());
      if (inserted) network.dimensions.push_back(bond_dimension);
      network.tensors[i].push_back(it->second);
    }
  }
  validate(network, source);
  return network;
}

inline Network read_rlsolver_file(const std::filesystem::path& path, std::int64_t bond_dimension = 2) {
  return parse_rlsolver(detail::read_text_file(path), path.string(), bond_dimension);
}

// Writes the adjacency lists on one line, "[[19, 20, 3], [20, 43, 6], ...]", row t listing the
// other carrier of each index of tensor t in order. The format holds a plain graph, so this
// throws std::invalid_argument for an output, an index not on exactly two tensors, two tensors
// sharing two indices, or dimensions that are not all equal (the reader's bond_dimension).
inline std::string format_rlsolver(const Network& network) {
  constexpr std::string_view where = "format_rlsolver";
  validate(network, where);
  detail::require(network.output.empty(), where, "the network has outputs; RLSolver lists are closed networks");
  std::vector<std::vector<Index>> carriers(network.dimensions.size());
  for (Index t = 0; t < network.tensor_count(); ++t)
    for (const Index i : network.tensors[static_cast<std::size_t>(t)]) carriers[static_cast<std::size_t>(i)].push_back(t);
  for (Index i = 0; i < network.index_count(); ++i) {
    detail::require(carriers[static_cast<std::size_t>(i)].size() == 2, where, "index ", i, " is on ",
                    carriers[static_cast<std::size_t>(i)].size(), " tensors; each must be on exactly two");
    detail::require(network.dimensions[static_cast<std::size_t>(i)] == network.dimensions[0], where, "index ", i,
                    " has dimension ", network.dimensions[static_cast<std::size_t>(i)], " and index 0 has ",
                    network.dimensions[0], "; the format carries one dimension for all");
  }
  std::string out = "[";
  for (Index t = 0; t < network.tensor_count(); ++t) {
    if (t > 0) out += ", ";
    out += '[';
    std::vector<Index> neighbours;
    for (const Index i : network.tensors[static_cast<std::size_t>(t)]) {
      const std::vector<Index>& pair = carriers[static_cast<std::size_t>(i)];
      const Index other = pair[0] == t ? pair[1] : pair[0];
      detail::require(std::find(neighbours.begin(), neighbours.end(), other) == neighbours.end(), where, "tensors ",
                      t, " and ", other, " share two indices; an adjacency list holds one");
      if (!neighbours.empty()) out += ", ";
      out += std::to_string(other);
      neighbours.push_back(other);
    }
    out += ']';
  }
  out += "]\n";
  return out;
}

inline void write_rlsolver_file(const std::filesystem::path& path, const Network& network) {
  detail::write_text_file(path, format_rlsolver(network));
}

// ------------------------------------------------------------------- tensor train and ring

namespace detail {
inline Network chain_of_cores(Index cores, std::int64_t bond_dimension, std::int64_t physical_dimension, bool closed,
                              std::string_view where) {
  require(cores >= (closed ? 3 : 2), where, "cores must be >= ", closed ? 3 : 2, ", got ", cores);
  require(cores <= (Index{1} << 24), where, "cores must be <= 2^24, got ", cores);
  require(bond_dimension >= 1, where, "bond_dimension must be >= 1, got ", bond_dimension);
  require(physical_dimension >= 1, where, "physical_dimension must be >= 1, got ", physical_dimension);
  const Index bonds = closed ? cores : cores - 1;
  Network network;
  network.tensors.resize(static_cast<std::size_t>(cores));
  // Ids 0..N-1: the physical legs p<k>; then N + k: the bond b<k> between core k and k + 1 (mod N).
  for (Index k = 0; k < cores; ++k) {
    network.dimensions.push_back(physical_dimension);
    network.index_names.push_back(std::string("p").append(std::to_string(k)));
    network.output.push_back(k);
  }
  for (Index k = 0; k < bonds; ++k) {
    network.dimensions.push_back(bond_dimension);
    network.index_names.push_back(std::string("b").append(std::to_string(k)));
  }
  for (Index k = 0; k < cores; ++k) {
    std::vector<Index>& core = network.tensors[static_cast<std::size_t>(k)];
    if (k > 0) core.push_back(cores + k - 1);          // the left bond
    else if (closed) core.push_back(cores + bonds - 1);  // core 0 closes the ring
    core.push_back(k);                                   // the physical leg
    if (k < bonds) core.push_back(cores + k);            // the right bond
  }
  return network;
}
}  // namespace detail

// N cores in an open chain (Table 10's tensor train): core k carries (left bond, physical leg
// p<k>, right bond), the end cores one bond; every physical leg is an output, in order p0..pN-1.
// Throws std::invalid_argument unless 2 <= cores <= 2^24 and both dimensions are >= 1.
// Contracting left to right, ((0 1) 2) ..., costs F = sum_{k=2}^{N-1} D^2 d^k + D d^N, which is
// 3 * 2^(N+1) - 16 for D = d = 2 (log10 F = 30.881 at N = 100); meeting in the middle costs
// 2^(N+1) (1 + O(2^(-N/2))), log10 F = (N + 1) log10 2 = 30.404 at N = 100 (tests/tnco).
inline Network tensor_train(Index cores, std::int64_t bond_dimension = 2, std::int64_t physical_dimension = 2) {
  return detail::chain_of_cores(cores, bond_dimension, physical_dimension, false, "tensor_train");
}

// The same chain closed into a ring: bond b<N-1> joins core N-1 to core 0 (core 0 carries it
// first). Throws std::invalid_argument unless 3 <= cores <= 2^24 and both dimensions are >= 1.
inline Network tensor_ring(Index cores, std::int64_t bond_dimension = 2, std::int64_t physical_dimension = 2) {
  return detail::chain_of_cores(cores, bond_dimension, physical_dimension, true, "tensor_ring");
}

// ----------------------------------------------------------------------------------- paths

namespace detail {
inline std::vector<PathStep> parse_steps(std::string_view text, std::string_view source) {
  const LiteralNode root = parse_literal(text, source);
  if (!root.is_sequence) fail_at(source, root.line, "expected a list of pairs, found the number ", root.value);
  std::vector<PathStep> steps;
  for (std::size_t t = 0; t < root.items.size(); ++t) {
    const LiteralNode& step = root.items[t];
    if (!step.is_sequence) fail_at(source, step.line, "step ", t, " must be a pair, found the number ", step.value);
    if (step.items.size() != 2)
      fail_at(source, step.line, "step ", t, " has ", step.items.size(),
              " entries; only pairwise steps (two tensors) are supported");
    PathStep pair{};
    for (std::size_t k = 0; k < 2; ++k) {
      const LiteralNode& id = step.items[k];
      if (id.is_sequence) fail_at(source, id.line, "step ", t, " holds a nested list where a tensor was expected");
      if (id.value < 0 || id.value > std::numeric_limits<std::int32_t>::max())
        fail_at(source, id.line, "step ", t, " names tensor ", id.value, ", outside [0, 2^31)");
      pair[k] = static_cast<Index>(id.value);
    }
    steps.push_back(pair);
  }
  return steps;
}

inline std::string format_steps(const std::vector<PathStep>& steps) {
  std::string out = "[";
  for (std::size_t t = 0; t < steps.size(); ++t) {
    if (t > 0) out += ", ";
    out += '[';
    out += std::to_string(steps[t][0]);
    out += ", ";
    out += std::to_string(steps[t][1]);
    out += ']';
  }
  out += "]\n";
  return out;
}
}  // namespace detail

// Reads a path written as one list of pairs, [[0, 1], [2, 0]] or [(0, 1), (2, 0)], over any
// number of lines ('#' starts a comment). Throws std::invalid_argument ("<source>:<line>: ...")
// for a malformed list, a step that is not a pair (opt_einsum's steps of one or three tensors
// are not supported) or a negative id. With tensor_count >= 0 the path is also checked to be
// complete for that many tensors (validate_ssa_path / linear_to_ssa, the message naming source).
inline LinearPath parse_linear_path(std::string_view text, std::string_view source = "path", Index tensor_count = -1) {
  LinearPath path{detail::parse_steps(text, source)};
  if (tensor_count >= 0) linear_to_ssa(tensor_count, path, source);
  return path;
}
inline SsaPath parse_ssa_path(std::string_view text, std::string_view source = "path", Index tensor_count = -1) {
  SsaPath path{detail::parse_steps(text, source)};
  if (tensor_count >= 0) validate_ssa_path(tensor_count, path, source);
  return path;
}
inline LinearPath read_linear_path_file(const std::filesystem::path& path, Index tensor_count = -1) {
  return parse_linear_path(detail::read_text_file(path), path.string(), tensor_count);
}
inline SsaPath read_ssa_path_file(const std::filesystem::path& path, Index tensor_count = -1) {
  return parse_ssa_path(detail::read_text_file(path), path.string(), tensor_count);
}

// "[[0, 1], [2, 0]]\n": valid JSON, and a Python literal opt_einsum takes as optimize= (for a
// linear path).
inline std::string format_path(const LinearPath& path) { return detail::format_steps(path.steps); }
inline std::string format_path(const SsaPath& path) { return detail::format_steps(path.steps); }
inline void write_path_file(const std::filesystem::path& file, const LinearPath& path) {
  detail::write_text_file(file, format_path(path));
}
inline void write_path_file(const std::filesystem::path& file, const SsaPath& path) {
  detail::write_text_file(file, format_path(path));
}

}  // namespace kspin::tnco
