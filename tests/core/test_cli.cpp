// Tests for kspin/core/cli.hpp: typed flag values, their messages, and the exit-code convention.
#include "support/helpers.hpp"

#include <kspin/core/cli.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>

using namespace kspin;

TEST_CASE("cli: integers are parsed whole and checked against their range", "[core][cli]") {
  CHECK(cli::parse_integer("--n", "42", 1, 100) == 42);
  CHECK(cli::parse_integer("--n", "-3", -5, 5) == -3);
  REQUIRE_INVALID(cli::parse_integer("--n", "4x", 1, 100), "--n needs an integer, got '4x'");
  REQUIRE_INVALID(cli::parse_integer("--n", "", 1, 100), "--n needs an integer, got ''");
  REQUIRE_INVALID(cli::parse_integer("--n", "1.5", 1, 100), "--n needs an integer, got '1.5'");
  REQUIRE_INVALID(cli::parse_integer("--n", "0", 1, 100), "--n must lie in [1, 100], got 0");
  REQUIRE_INVALID(cli::parse_integer("--n", "99999999999999999999", 1, 100), "--n must lie in [1, 100]");
  CHECK(cli::parse_seed("--seed", "7") == 7u);
  REQUIRE_INVALID(cli::parse_seed("--seed", "-1"), "--seed must lie in [0, ");
}

TEST_CASE("cli: reals must be finite and in range", "[core][cli]") {
  CHECK(cli::parse_real("--x", "0.25", 0.0, 1.0) == 0.25);
  CHECK(cli::parse_real("--x", "1e-3", 0.0, 1.0) == 1e-3);
  REQUIRE_INVALID(cli::parse_real("--x", "abc", 0.0, 1.0), "--x needs a number, got 'abc'");
  REQUIRE_INVALID(cli::parse_real("--x", "0.5s", 0.0, 1.0), "--x needs a number, got '0.5s'");
  REQUIRE_INVALID(cli::parse_real("--x", "nan", 0.0, 1.0), "--x must lie in [0, 1], got nan");
  REQUIRE_INVALID(cli::parse_real("--x", "inf", 0.0, 1e300), "--x must lie in");
  REQUIRE_INVALID(cli::parse_real("--x", "1e999", 0.0, 1.0), "--x must lie in");
  REQUIRE_INVALID(cli::parse_real("--x", "2", 0.0, 1.0), "--x must lie in [0, 1], got 2");
  // Decimal only, nothing around it (a CLI probe's finding: stod read "0x10" as 16 and " 1" as 1)
  REQUIRE_INVALID(cli::parse_real("--x", "0x10", 0.0, 100.0), "--x needs a number, got '0x10'");
  REQUIRE_INVALID(cli::parse_real("--x", " 1", 0.0, 100.0), "--x needs a number, got ' 1'");
  REQUIRE_INVALID(cli::parse_real("--x", "1 ", 0.0, 100.0), "--x needs a number, got '1 '");
  REQUIRE_INVALID(cli::parse_real("--x", "+", 0.0, 100.0), "--x needs a number, got '+'");
  REQUIRE_INVALID(cli::parse_real("--x", "+-1", -5.0, 100.0), "--x needs a number, got '+-1'");
  CHECK(cli::parse_real("--x", "+2.5", 0.0, 100.0) == 2.5);
  CHECK(cli::parse_real("--x", "-2.5e1", -100.0, 100.0) == -25.0);
  CHECK(cli::parse_real("--x", ".5", 0.0, 1.0) == 0.5);
  // A subnormal or an underflow is a tiny number in range, not an overflow
  CHECK(cli::parse_real("--x", "4.9e-324", 0.0, 1.0) == 4.9e-324);
  CHECK(cli::parse_real("--x", "1e-400", 0.0, 1.0) == 0.0);
  REQUIRE_INVALID(cli::parse_real("--x", "-1e999", -1.0, 1.0), "--x must lie in [-1, 1], got -1e999");
}

TEST_CASE("cli: the argument cursor hands out flags and their values", "[core][cli]") {
  char program[] = "prog", flag[] = "--steps", value[] = "10", last[] = "--json";
  char* argv[] = {program, flag, value, last};
  cli::ArgumentCursor arguments(4, argv);
  CHECK(arguments.next() == "--steps");
  CHECK(arguments.value_of("--steps") == "10");
  CHECK(arguments.next() == "--json");
  CHECK(arguments.done());
  REQUIRE_INVALID(arguments.value_of("--json"), "--json needs a value");
  CHECK(cli::ArgumentCursor::is_flag("--x"));
  CHECK_FALSE(cli::ArgumentCursor::is_flag("file.txt"));
}

TEST_CASE("cli: run_program maps bad input to 2 and run-time failures to 1", "[core][cli]") {
  CHECK(cli::run_program("prog", "", [] { return 0; }) == 0);
  CHECK(cli::run_program("prog", "", [] { return 3; }) == 3);
  CHECK(cli::run_program("prog", "usage\n", []() -> int { throw std::invalid_argument("bad flag"); }) == 2);
  CHECK(cli::run_program("prog", "", []() -> int { detail::fail_io("file.txt", "cannot open"); }) == 1);
  CHECK(cli::run_program("prog", "", []() -> int { detail::fail("file.txt:3", "malformed"); }) == 2);
  CHECK(cli::run_program("prog", "", []() -> int { throw std::bad_alloc(); }) == 1);
}

TEST_CASE("cli: parse_and_run parses, then runs, and maps failures of either to exit codes", "[core][cli]") {
  CHECK(kspin::cli::parse_and_run("p", "", [] { return 7; }, [](int options) { return options == 7 ? 0 : 3; }) == 0);
  CHECK(kspin::cli::parse_and_run("p", "", []() -> int { kspin::cli::bad_argument("bad flag"); }, [](int) { return 0; }) == 2);
  CHECK(kspin::cli::parse_and_run("p", "", [] { return 1; }, [](int) -> int { throw std::runtime_error("disk"); }) == 1);
  CHECK(kspin::cli::json_string("a\"b\\c\n") == "\"a\\\"b\\\\c\\n\"");
}

TEST_CASE("error: fail is bad input, fail_io is a run-time failure", "[core][error]") {
  REQUIRE_INVALID(detail::fail("where", "x must be > ", 0), "kspin: where: x must be > 0");
  REQUIRE_RUNTIME_ERROR(detail::fail_io("data.txt", "cannot open the file"), "kspin: data.txt: cannot open the file");
  bool invalid_is_runtime = false;
  try {
    detail::fail("where", "bad");
  } catch (const std::runtime_error&) {
    invalid_is_runtime = true;
  } catch (const std::invalid_argument&) {
  }
  CHECK_FALSE(invalid_is_runtime);  // the two kinds never mix up in a catch
}
