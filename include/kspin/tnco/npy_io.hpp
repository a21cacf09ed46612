// kspin/tnco/npy_io.hpp - numpy's .npy files (format versions 1.0, 2.0 and 3.0), the tensors a
// contraction reads: "\x93NUMPY", the version (2 bytes), the header's length (2 bytes little-endian
// in 1.0, 4 in 2.0 and 3.0), the header (a Python dict literal: {'descr': '<f8', 'fortran_order':
// False, 'shape': (2, 3), }), then the entries. Facts from numpy's format documentation
// (numpy.lib.format), not code. Read: little-endian (or single-byte) float32, float64, complex64
// and complex128, C order; anything else is refused with the reason.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"

#include <complex>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::tnco {

struct NpyArray {
  std::vector<std::int64_t> shape;            // () for a scalar
  std::string dtype;                          // float32, float64, complex64 or complex128
  std::vector<std::complex<double>> values;   // C order (the last index fastest), in double precision
};

namespace detail {

// The text after `key` ('key': ...) in the header, or empty when absent.
inline std::string_view npy_field(std::string_view header, std::string_view key) {
  std::string quoted_single = "'";  // not "'" + std::string(key): GCC 12 warns falsely on it
  quoted_single += key;
  quoted_single += '\'';
  std::size_t at = header.find(quoted_single);
  if (at == std::string_view::npos) return {};
  at = header.find(':', at + quoted_single.size());
  if (at == std::string_view::npos) return {};
  std::string_view rest = header.substr(at + 1);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  return rest;
}

}  // namespace detail

// Parses the bytes of a .npy file; `source` names it in messages. Throws std::invalid_argument
// ("kspin: <source>: ...") for a file that is not .npy, an unsupported dtype, Fortran order, a bad
// shape or a size that does not match the shape.
inline NpyArray parse_npy(std::string_view bytes, std::string_view source = "npy") {
  const std::string where = std::string(source);
  detail::require(bytes.size() >= 10 && bytes.substr(0, 6) == std::string_view("\x93NUMPY", 6), where,
                  "not a .npy file (no \\x93NUMPY magic)");
  const auto major = static_cast<unsigned char>(bytes[6]);
  detail::require(major >= 1 && major <= 3, where, "unsupported .npy format version ", int{major});
  std::size_t header_length = 0, offset = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) | (std::size_t{static_cast<unsigned char>(bytes[9])} << 8);
    offset = 10;
  } else {
    detail::require(bytes.size() >= 12, where, "the file ends inside its header");
    for (int b = 0; b < 4; ++b) header_length |= std::size_t{static_cast<unsigned char>(bytes[8 + b])} << (8 * b);
    offset = 12;
  }
  detail::require(header_length <= bytes.size() - offset, where, "the file ends inside its header");
  const std::string_view header = bytes.substr(offset, header_length);
  offset += header_length;
  NpyArray array;
  const std::string_view descr = detail::npy_field(header, "descr");
  struct Kind {
    std::string_view code, name;
    int bytes;
    bool complex;
  };
  static constexpr Kind kinds[] = {{"f4'", "float32", 4, false}, {"f8'", "float64", 8, false},
                                   {"c8'", "complex64", 8, true}, {"c16'", "complex128", 16, true}};
  const Kind* kind = nullptr;
  if (descr.size() >= 2 && descr[0] == '\'' && (descr[1] == '<' || descr[1] == '|' || descr[1] == '='))
    for (const Kind& candidate : kinds)
      if (descr.substr(2, candidate.code.size()) == candidate.code) kind = &candidate;
  detail::require(kind != nullptr, where, "dtype ", detail::quoted_excerpt(descr.substr(0, descr.find(','))),
                  " is not little-endian float32, float64, complex64 or complex128");
  array.dtype = std::string(kind->name);
  const std::string_view order = detail::npy_field(header, "fortran_order");
  detail::require(order.starts_with("False"), where,
                  "fortran_order is not False (save a C-ordered array: numpy.ascontiguousarray)");
  std::string_view shape = detail::npy_field(header, "shape");
  const std::size_t close = shape.find(')');
  detail::require(!shape.empty() && shape.front() == '(' && close != std::string_view::npos, where,
                  "the header has no shape tuple");
  shape = shape.substr(1, close - 1);
  std::uint64_t count = 1;
  for (std::size_t at = 0; at < shape.size();) {
    while (at < shape.size() && (shape[at] == ' ' || shape[at] == ',')) ++at;
    if (at == shape.size()) break;
    std::uint64_t d = 0;
    std::size_t digits = 0;
    for (; at < shape.size() && shape[at] >= '0' && shape[at] <= '9' && digits < 19; ++at, ++digits)
      d = 10 * d + static_cast<std::uint64_t>(shape[at] - '0');
    detail::require(digits > 0 && (at == shape.size() || shape[at] == ',' || shape[at] == ' '), where,
                    "the shape must be a tuple of integers, got (", shape, ")");
    detail::require(d >= 1 && count <= (std::uint64_t{1} << 40) / d, where,
                    "the shape (", shape, ") has a zero dimension or more than 2^40 entries");
    count *= d;
    array.shape.push_back(static_cast<std::int64_t>(d));
  }
  const std::uint64_t expected = count * static_cast<std::uint64_t>(kind->bytes);
  detail::require(bytes.size() - offset == expected, where, "the data has ", bytes.size() - offset, " bytes, the shape and dtype call for ",
                  expected);
  array.values.resize(static_cast<std::size_t>(count));
  const char* data = bytes.data() + offset;
  for (std::size_t e = 0; e < array.values.size(); ++e) {
    double re = 0, im = 0;
    if (kind->bytes == 4 || (kind->complex && kind->bytes == 8)) {
      float parts[2] = {0, 0};
      std::memcpy(parts, data + e * static_cast<std::size_t>(kind->bytes), static_cast<std::size_t>(kind->bytes));
      re = parts[0];
      im = parts[1];
    } else {
      double parts[2] = {0, 0};
      std::memcpy(parts, data + e * static_cast<std::size_t>(kind->bytes), static_cast<std::size_t>(kind->bytes));
      re = parts[0];
      im = parts[1];
    }
    array.values[e] = {re, kind->complex ? im : 0.0};
  }
  return array;
}

// Reads a .npy file (parse_npy; std::runtime_error when it cannot be read).
inline NpyArray read_npy_file(const std::filesystem::path& path) {
  return parse_npy(kspin::detail::read_text_file(path), path.string());
}

}  // namespace kspin::tnco
