// kspin/tnco/json_value.hpp - reading JSON (RFC 8259) into a tree of values that keep their
// line, for the cotengra reader's errors. Writing JSON is kspin/core/json.hpp's.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/text_scan.hpp"

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_set>
#include <utility>
#include <vector>

namespace kspin::tnco {

namespace detail {

// A JSON value with the line it starts on.
struct JsonValue {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  std::string text;  // a string's contents (UTF-8), or a number as written
  std::vector<JsonValue> items;
  // An object's members in file order, keys unique: member_names[m] names member_values[m]. (Two
  // vectors, not one of pairs: a std::pair of the still incomplete JsonValue is undefined, and
  // clang's standard library refuses it.)
  std::vector<std::string> member_names;
  std::vector<JsonValue> member_values;
  std::size_t line = 1;

  const JsonValue* find(std::string_view key) const {
    for (std::size_t m = 0; m < member_names.size(); ++m)
      if (member_names[m] == key) return &member_values[m];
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
    if (position_ < text_.size()) fail_here("unexpected ", quoted_excerpt(text_.substr(position_, 20)), " after the JSON value");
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
      // Repeated keys: the first members compared one by one, then a hash set (a size_dict can
      // have a key per index: comparing each with all before it would be quadratic).
      constexpr std::size_t compared_one_by_one = 16;
      std::unordered_set<std::string> seen;
      while (true) {
        skip_space();
        if (position_ == text_.size() || text_[position_] != '"') fail_here("expected a string key in the object");
        const std::size_t key_line = line_;
        std::string key = parse_string();
        if (value.member_names.size() == compared_one_by_one) seen.insert(value.member_names.begin(), value.member_names.end());
        const bool repeated = value.member_names.size() < compared_one_by_one ? value.find(key) != nullptr : !seen.insert(key).second;
        if (repeated) fail_at(source_, key_line, "the object repeats the key \"", key, "\"");
        skip_space();
        if (!consume(":")) fail_here("expected ':' after the key \"", key, "\"");
        skip_space();
        JsonValue member = parse_value(depth + 1);
        value.member_names.push_back(std::move(key));
        value.member_values.push_back(std::move(member));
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
    fail_here("expected a JSON value, found ", quoted_excerpt(text_.substr(position_, 20)));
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

}  // namespace detail

}  // namespace kspin::tnco
