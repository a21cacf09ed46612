// Tests for kspin/tnco/npy_io.hpp: .npy bytes made here (format 1.0 and 2.0 headers) in the four
// dtypes, and the refusals: no magic, an unknown version, big-endian or integer dtypes, Fortran
// order, a bad shape, data of the wrong size.
#include "support/helpers.hpp"

#include "kspin/tnco/npy_io.hpp"

#include <catch2/catch.hpp>

#include <complex>
#include <cstring>
#include <string>
#include <vector>

using namespace kspin::tnco;

namespace {

// A .npy file: the magic, `version`, the header padded with spaces to a multiple of 64 bytes
// (ending in '\n'), then `data`.
std::string npy_test_file(const std::string& dict, const std::string& data, int version = 1) {
  const std::size_t preamble = version == 1 ? 10 : 12;
  std::string header = dict;
  while ((preamble + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string file("\x93NUMPY", 6);
  file += static_cast<char>(version);
  file += '\0';
  const std::size_t length = header.size();
  file += static_cast<char>(length & 0xff);
  file += static_cast<char>((length >> 8) & 0xff);
  if (version != 1) file += std::string(2, '\0');
  return file + header + data;
}

template <class T> std::string npy_test_bytes(const std::vector<T>& values) {
  std::string bytes(values.size() * sizeof(T), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

}  // namespace

TEST_CASE("npy: the four dtypes, C order, format 1.0 and 2.0", "[tnco][npy]") {
  const NpyArray f8 = parse_npy(npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }",
                                              npy_test_bytes(std::vector<double>{0, 1, 2, 3, 4, 5.5})));
  CHECK(f8.dtype == "float64");
  CHECK(f8.shape == std::vector<std::int64_t>{2, 3});
  REQUIRE(f8.values.size() == 6);
  CHECK(f8.values[5] == std::complex<double>(5.5, 0));
  const NpyArray f4 = parse_npy(npy_test_file("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }",
                                              npy_test_bytes(std::vector<float>{1.5f, -2, 3})), "f4.npy");
  CHECK(f4.dtype == "float32");
  CHECK(f4.values[1] == std::complex<double>(-2, 0));
  const NpyArray c8 = parse_npy(npy_test_file("{'descr': '<c8', 'fortran_order': False, 'shape': (1, 2), }",
                                              npy_test_bytes(std::vector<float>{1, 2, 3, -4}), 2));
  CHECK(c8.dtype == "complex64");
  CHECK(c8.values[1] == std::complex<double>(3, -4));
  const NpyArray c16 = parse_npy(npy_test_file("{'descr': '<c16', 'fortran_order': False, 'shape': (), }",
                                               npy_test_bytes(std::vector<double>{0.25, -0.5})));
  CHECK(c16.dtype == "complex128");
  CHECK(c16.shape.empty());
  CHECK(c16.values == std::vector<std::complex<double>>{{0.25, -0.5}});
}

TEST_CASE("npy: malformed and unsupported files are refused with the reason", "[tnco][npy]") {
  const std::string six = npy_test_bytes(std::vector<double>(6, 1.0));
  REQUIRE_INVALID(parse_npy("PK\x03\x04 not numpy", "x.npy"), "x.npy", "not a .npy file");
  std::string future = npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': (6,), }", six);
  future[6] = 9;
  REQUIRE_INVALID(parse_npy(future), "unsupported .npy format version 9");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '>f8', 'fortran_order': False, 'shape': (6,), }", six)),
                  "is not little-endian float32, float64, complex64 or complex128");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '<i8', 'fortran_order': False, 'shape': (6,), }", six)), "'<i8'");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", six)),
                  "fortran_order is not False");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2, x), }", six)),
                  "the shape must be a tuple of integers");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 0), }", six)),
                  "has a zero dimension");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': (7,), }", six)),
                  "the data has 48 bytes, the shape and dtype call for 56");
  REQUIRE_INVALID(parse_npy(npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': 6, }", six)), "no shape tuple");
  std::string cut = npy_test_file("{'descr': '<f8', 'fortran_order': False, 'shape': (6,), }", six);
  cut.resize(20);
  REQUIRE_INVALID(parse_npy(cut), "the file ends inside its header");
}
