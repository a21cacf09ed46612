// Tests for kspin/core/json.hpp: escaping, number forms and the object writer.
#include <kspin/core/json.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

using namespace kspin;

TEST_CASE("json: strings escape quotes, backslashes and control characters", "[core][json]") {
  CHECK(json::quoted("a\"b\\c\n") == "\"a\\\"b\\\\c\\n\"");
  CHECK(json::quoted(std::string("\t\r\x01\x1f", 4)) == "\"\\t\\r\\u0001\\u001f\"");
  CHECK(json::quoted("G14 \xc3\xa9") == "\"G14 \xc3\xa9\"");  // UTF-8 passes through
}

TEST_CASE("json: numbers read back exactly; non-finite ones are null", "[core][json]") {
  std::string out;
  json::append_number(out, 0.1);
  CHECK(out == "0.1");
  out.clear();
  json::append_number(out, 1.0 / 3.0);
  CHECK(std::stod(out) == 1.0 / 3.0);
  out.clear();
  json::append_number(out, 602.3610123456, 6);
  CHECK(out == "602.361");
  out.clear();
  json::append_number(out, std::numeric_limits<double>::quiet_NaN());
  CHECK(out == "null");
  out.clear();
  json::append_number(out, -std::numeric_limits<double>::infinity());
  CHECK(out == "null");
  out.clear();
  json::append_number(out, std::int64_t{-9007199254740993});
  CHECK(out == "-9007199254740993");
}

TEST_CASE("json: an object keeps the order of its fields", "[core][json]") {
  json::JsonObject inner;
  inner.add("n", 3);
  json::JsonObject line;
  const std::vector<double> cuts{1.5, 2};
  line.add("instance", "G1").add("cut", 11624.0).add("ok", true).add("inner", inner)
      .add_array("cuts", std::span<const double>(cuts)).add_null("none").add_raw("raw", "[1, 2]");
  CHECK(line.str() ==
        "{\"instance\": \"G1\", \"cut\": 11624, \"ok\": true, \"inner\": {\"n\": 3}, \"cuts\": [1.5, 2], "
        "\"none\": null, \"raw\": [1, 2]}");
  CHECK(json::JsonObject().str() == "{}");
}

TEST_CASE("json: a digit count for the object, fixed decimals, arrays of strings and objects, merging",
          "[core][json]") {
  json::JsonObject ten(10);
  ten.add("x", 1.0 / 3.0).add("y", 2.0 / 3.0, 3).add_fixed("z", 301.33104, 6).add_array("v", std::vector<double>{0.1, 1e-7});
  CHECK(ten.str() == "{\"x\": 0.3333333333, \"y\": 0.667, \"z\": 301.331040, \"v\": [0.1, 1e-07]}");
  json::JsonObject first, second;
  first.add("a", 1);
  second.add("b", "two").add_array("names", std::vector<std::string>{"x\"", "y"});
  first.merge(second).merge(json::JsonObject());
  CHECK(first.str() == "{\"a\": 1, \"b\": \"two\", \"names\": [\"x\\\"\", \"y\"]}");
  json::JsonObject list;
  list.add_array("seeds", std::vector<json::JsonObject>{first, json::JsonObject()});
  CHECK(list.str() == "{\"seeds\": [" + first.str() + ", {}]}");
  json::JsonObject bad;
  bad.add_fixed("nan", std::nan(""), 2);
  CHECK(bad.str() == "{\"nan\": null}");
}
