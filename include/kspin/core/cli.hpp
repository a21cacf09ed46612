// kspin/core/cli.hpp - command-line parsing for programs built on kspin (kspin-demo,
// kspin-maxcut, kspin-mimo, kspin-rl and the bench/ programs use it), and their exit-code
// convention:
//   0  success;
//   1  a failure while running: a file that cannot be opened, read or written (std::runtime_error,
//      or any other std::exception);
//   2  bad input: an unknown or malformed option, a value out of range, a malformed input file
//      (std::invalid_argument);
//   130 / 143  an interrupt (SIGINT / SIGTERM, kspin/core/interrupt.hpp) ended the run: its best
//      result so far was written, with "interrupted": true in the JSON line (exit_code_of).
// Not included by kspin/kspin.hpp; include it in your program's main file.
#pragma once

#include "kspin/core/interrupt.hpp"
#include "kspin/core/json.hpp"
#include "kspin/core/status.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace kspin::cli {

// Throws std::invalid_argument(message): a bad argument (exit code 2).
[[noreturn]] inline void bad_argument(const std::string& message) { throw std::invalid_argument(message); }

// `text` as an integer in [low, high]; otherwise "<flag> needs an integer, got '<text>'" or
// "<flag> must lie in [low, high], got <text>".
inline long long parse_integer(std::string_view flag, std::string_view text, long long low, long long high) {
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [used, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error == std::errc::invalid_argument || used != end)
    bad_argument(std::string(flag) + " needs an integer, got '" + std::string(text) + "'");
  if (error == std::errc::result_out_of_range || value < low || value > high)
    bad_argument(std::string(flag) + " must lie in [" + std::to_string(low) + ", " + std::to_string(high) +
                 "], got " + std::string(text));
  return value;
}

// A seed: an integer in [0, 2^62].
inline std::uint64_t parse_seed(std::string_view flag, std::string_view text) {
  return static_cast<std::uint64_t>(parse_integer(flag, text, 0, 1LL << 62));
}

// `text` as a finite number in [low, high] (NaN and Inf are refused); otherwise
// "<flag> needs a number, got '<text>'" or "<flag> must lie in [low, high], got <text>".
inline double parse_real(std::string_view flag, std::string_view text, double low, double high) {
  const std::string copy(text);
  // A decimal number (an optional sign, digits, exponent) and nothing else: from_chars takes no
  // blanks and no hex, unlike stod, which read " 1" as 1 and "0x10" as 16
  const char* first = copy.data() + (copy.size() > 1 && copy[0] == '+' && copy[1] != '-' ? 1 : 0);
  const char* last = copy.data() + copy.size();
  double value = 0;
  const std::from_chars_result read = std::from_chars(first, last, value, std::chars_format::general);
  if (copy.empty() || read.ptr != last || (read.ec != std::errc{} && read.ec != std::errc::result_out_of_range))
    bad_argument(std::string(flag) + " needs a number, got '" + copy + "'");
  if (read.ec == std::errc::result_out_of_range) value = std::strtod(copy.c_str(), nullptr);  // +-HUGE_VAL or tiny
  if (!std::isfinite(value) || value < low || value > high) {
    std::ostringstream message;
    message << flag << " must lie in [" << low << ", " << high << "], got " << copy;
    bad_argument(message.str());
  }
  return value;
}

// `text` as a JSON string literal (kspin/core/json.hpp: the one escaper of kspin).
inline std::string json_string(std::string_view text) { return json::quoted(text); }

// Walks argv from `first`: flags, their values and positional arguments.
class ArgumentCursor {
 public:
  ArgumentCursor(int argc, char** argv, int first = 1) : argc_(argc), argv_(argv), next_(first) {}
  bool done() const { return next_ >= argc_; }
  // The next argument (a flag or a positional one).
  std::string next() { return argv_[next_++]; }
  // The value that follows `flag`; "<flag> needs a value" when there is none.
  std::string value_of(std::string_view flag) {
    if (done()) bad_argument(std::string(flag) + " needs a value (see --help)");
    return argv_[next_++];
  }
  static bool is_flag(std::string_view argument) { return argument.size() > 2 && argument.substr(0, 2) == "--"; }

 private:
  int argc_;
  char** argv_;
  int next_;
};

// A run's exit code by its status: interrupt_exit_code() (130, 143) for Status::interrupted, else 0.
inline int exit_code_of(Status status) { return status == Status::interrupted ? interrupt_exit_code() : 0; }

// When `flag` asks for help (--help or -h): prints `usage` on stdout and ends the program with
// exit code 0.
inline void exit_with_usage_on_help(std::string_view flag, std::string_view usage) {
  if (flag != "--help" && flag != "-h") return;
  std::cout << usage;
  std::cout.flush();
  std::exit(0);
}

// Runs `body` (returning the exit code) and maps exceptions to the convention above, printing
// "<program>: <message>" on stderr; `usage` follows a bad-argument message when it is non-empty.
inline int run_program(std::string_view program, std::string_view usage, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& error) {
    std::cerr << program << ": " << error.what() << '\n';
    if (!usage.empty()) std::cerr << usage;
    return 2;
  } catch (const std::exception& error) {
    std::cerr << program << ": " << error.what() << '\n';
    return 1;
  }
}

// A program's main in two phases: `parse()` returns the options (a bad argument prints its
// message and `usage`, exit 2), then `run(options)` returns the exit code (its failures print
// the message only: exit 2 for bad input such as a malformed file, 1 otherwise).
template <class Parse, class Run>
int parse_and_run(std::string_view program, std::string_view usage, Parse&& parse, Run&& run) {
  std::invoke_result_t<Parse&> options{};
  const int parsed = run_program(program, usage, [&] {
    options = parse();
    return 0;
  });
  if (parsed != 0) return parsed;
  return run_program(program, "", [&] { return run(options); });
}

}  // namespace kspin::cli
