// kspin/core/error.hpp - the one error convention of kspin.
//
// Every piece of bad input (wrong sizes, K < 1, gamma outside (0, 1], NaN or Inf, an empty
// graph, an out-of-range parameter) raises std::invalid_argument. The message always reads
//     kspin: <where>: <parameter> <what is wrong>
// so that it names the function or struct and the parameter at fault. A malformed input file is
// bad input too (the message names the file and the line).
//
// A file or I/O failure (a file that cannot be opened, read or written, a disk that fills up) is
// not bad input: it raises std::runtime_error through fail_io, with the same message layout. The
// programs map the first to exit code 2 and the second to exit code 1 (kspin/core/cli.hpp).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace kspin::detail {

inline void append_part(std::string& text, std::string_view part) { text.append(part); }

template <class T>
  requires std::is_arithmetic_v<T>
void append_part(std::string& text, T value) {
  text.append(std::to_string(value));
}

// "kspin: <where>: <parts...>"; numbers are formatted with std::to_string.
template <class... Parts> std::string error_message(std::string_view where, const Parts&... parts) {
  std::string text = "kspin: ";
  text.append(where);
  text.append(": ");
  (append_part(text, parts), ...);
  return text;
}

// Throws std::invalid_argument(error_message(where, parts...)): bad input.
template <class... Parts> [[noreturn]] void fail(std::string_view where, const Parts&... parts) {
  throw std::invalid_argument(error_message(where, parts...));
}

// Throws std::runtime_error(error_message(where, parts...)): a file or I/O failure.
template <class... Parts> [[noreturn]] void fail_io(std::string_view where, const Parts&... parts) {
  throw std::runtime_error(error_message(where, parts...));
}

// The message is assembled only when `ok` is false, so a passing check allocates nothing.
template <class... Parts> void require(bool ok, std::string_view where, const Parts&... parts) {
  if (!ok) [[unlikely]] {
    fail(where, parts...);
  }
}

// The one way a parameters struct validates a nested one: nested.validate() is the single source
// of truth for its fields, and its std::invalid_argument is rethrown with the field path, e.g.
//     "kspin: DdpgParameters: h_term: HTermParameters: lambda must be finite and > 0".
// Every family's parameter structs use it for their nested structs.
template <class Nested> void validate_nested(const Nested& nested, std::string_view where, std::string_view field) {
  try {
    nested.validate();
  } catch (const std::invalid_argument& error) {
    std::string_view message = error.what();
    if (message.starts_with("kspin: ")) message.remove_prefix(7);
    fail(where, field, ": ", message);
  }
}

// Throws when any coefficient of `values` is NaN or +-Inf; `name` is the parameter's name.
template <class Derived>
void require_finite(const Eigen::DenseBase<Derived>& values, std::string_view where,
                    std::string_view name) {
  if (!values.allFinite()) fail(where, name, " contains NaN or Inf");
}

template <class Real>
void require_finite_scalar(Real value, std::string_view where, std::string_view name) {
  if (!std::isfinite(value)) fail(where, name, " is NaN or Inf");
}

}  // namespace kspin::detail
