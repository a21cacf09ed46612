// kspin/core/json.hpp - writing JSON: the one string escaper and number format of kspin, and
// JsonObject, which the programs use for their one-line results and the writers for their files.
//
// Numbers: integers as themselves; a double in the shortest form that reads back to the same
// double (std::to_chars), or with a given number of significant digits; NaN and +-Inf, which
// JSON cannot hold, as null.
#pragma once

#include <charconv>
#include <cmath>
#include <concepts>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace kspin::json {

// Appends `text` as a JSON string literal: quotes and backslashes escaped, \n \t \r by name,
// every other control character as \u00XX, other bytes (UTF-8) as they are.
inline void append_string(std::string& out, std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  out += '"';
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += "\\u00";
          out += hex[(static_cast<unsigned char>(c) >> 4) & 0xF];
          out += hex[static_cast<unsigned char>(c) & 0xF];
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

inline std::string quoted(std::string_view text) {
  std::string out;
  append_string(out, text);
  return out;
}

// Appends `value`: shortest round-trip form when significant_digits is 0, otherwise that many
// significant digits (%g style); null when it is not finite.
inline void append_number(std::string& out, double value, int significant_digits = 0) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[64];
  const std::to_chars_result written =
      significant_digits > 0
          ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, significant_digits)
          : std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, written.ptr);
}

template <std::integral Integer>
  requires(!std::same_as<Integer, bool>)
void append_number(std::string& out, Integer value) {
  char buffer[32];
  const std::to_chars_result written = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, written.ptr);
}

// Appends `value` with `decimals` digits after the point (%.*f style); null when not finite.
inline void append_fixed(std::string& out, double value, int decimals) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[400];  // |value| < 1.8e308: at most 309 digits before the point
  const std::to_chars_result written =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals < 0 ? 0 : (decimals > 60 ? 60 : decimals));
  out.append(buffer, written.ptr);
}

// A JSON object built field by field, in the order added:
//     JsonObject line;
//     line.add("instance", name).add("cut", result.cut).add("status", to_string(result.status));
//     std::cout << line.str() << '\n';   // {"instance": "G14", "cut": 3064, "status": "time_limit"}
// Doubles use the shortest round-trip form, or `significant_digits` of them when the object is
// made with a count (for a program whose lines have always shown, say, 10).
class JsonObject {
 public:
  explicit JsonObject(int significant_digits = 0) : digits_(significant_digits) {}

  JsonObject& add(std::string_view key, std::string_view text) {
    append_string(key_(key), text);
    return *this;
  }
  JsonObject& add(std::string_view key, const char* text) { return add(key, std::string_view(text)); }
  JsonObject& add(std::string_view key, const std::string& text) { return add(key, std::string_view(text)); }
  JsonObject& add(std::string_view key, bool value) {
    key_(key) += value ? "true" : "false";
    return *this;
  }
  template <std::integral Integer>
    requires(!std::same_as<Integer, bool>)
  JsonObject& add(std::string_view key, Integer value) {
    append_number(key_(key), value);
    return *this;
  }
  JsonObject& add(std::string_view key, double value) {
    append_number(key_(key), value, digits_);
    return *this;
  }
  JsonObject& add(std::string_view key, double value, int significant_digits) {
    append_number(key_(key), value, significant_digits);
    return *this;
  }
  JsonObject& add_fixed(std::string_view key, double value, int decimals) {
    append_fixed(key_(key), value, decimals);
    return *this;
  }
  JsonObject& add(std::string_view key, const JsonObject& object) {
    key_(key) += object.str();
    return *this;
  }
  // An array of numbers (doubles as add() writes them, or integers).
  template <class Number>
    requires std::is_arithmetic_v<Number>
  JsonObject& add_array(std::string_view key, std::span<const Number> values) {
    std::string& out = key_(key);
    out += '[';
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k > 0) out += ", ";
      if constexpr (std::is_floating_point_v<Number>) {
        append_number(out, static_cast<double>(values[k]), digits_);
      } else {
        append_number(out, values[k]);
      }
    }
    out += ']';
    return *this;
  }
  template <class Number>
    requires std::is_arithmetic_v<Number>
  JsonObject& add_array(std::string_view key, const std::vector<Number>& values) {
    return add_array(key, std::span<const Number>(values));
  }
  JsonObject& add_array(std::string_view key, const std::vector<std::string>& texts) {
    std::string& out = key_(key);
    out += '[';
    for (std::size_t k = 0; k < texts.size(); ++k) {
      if (k > 0) out += ", ";
      append_string(out, texts[k]);
    }
    out += ']';
    return *this;
  }
  JsonObject& add_array(std::string_view key, const std::vector<JsonObject>& objects) {
    std::string& out = key_(key);
    out += '[';
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (k > 0) out += ", ";
      out += objects[k].str();
    }
    out += ']';
    return *this;
  }
  // Appends `other`'s fields after this object's own.
  JsonObject& merge(const JsonObject& other) {
    if (other.body_.empty()) return *this;
    if (!body_.empty()) body_ += ", ";
    body_ += other.body_;
    return *this;
  }
  // `json` must already be a JSON value (an array or object written elsewhere); it is not checked.
  JsonObject& add_raw(std::string_view key, std::string_view json) {
    key_(key) += json;
    return *this;
  }
  JsonObject& add_null(std::string_view key) {
    key_(key) += "null";
    return *this;
  }

  bool empty() const { return body_.empty(); }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string& key_(std::string_view key) {
    if (!body_.empty()) body_ += ", ";
    append_string(body_, key);
    body_ += ": ";
    return body_;
  }
  int digits_ = 0;
  std::string body_;
};

}  // namespace kspin::json
