// The error convention (kspin/core/error.hpp): std::invalid_argument, "kspin: <where>: <message>".
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;

TEST_CASE("errors read kspin: where: message", "[error]") {
  try {
    detail::require(false, "SomeStruct", "field must be > 0");
    FAIL("require(false) did not throw");
  } catch (const std::invalid_argument& error) {
    CHECK(std::string(error.what()) == "kspin: SomeStruct: field must be > 0");
  }
  CHECK_NOTHROW(detail::require(true, "SomeStruct", "unused"));
  Vector<double> values = Vector<double>::Ones(3);
  CHECK_NOTHROW(detail::require_finite(values, "f", "values"));
  values[1] = -std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(detail::require_finite(values, "f", "values"), "kspin: f: values contains NaN or Inf");
  REQUIRE_INVALID(detail::require_finite_scalar(std::nan(""), "g", "gamma"), "kspin: g: gamma is NaN or Inf");
}
