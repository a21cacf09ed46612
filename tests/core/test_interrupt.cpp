// Tests for kspin/core/interrupt.hpp: the handler records the signal, the exit codes a program
// returns after an interrupt (cli.hpp's exit_code_of), a second signal's default action, reset.
#include <kspin/core/cli.hpp>
#include <kspin/core/interrupt.hpp>

#include <catch2/catch.hpp>

#include <csignal>

TEST_CASE("interrupt: the handler records SIGINT or SIGTERM; the exit code is 128 + the signal", "[core][interrupt]") {
  using namespace kspin;
  clear_interrupt();
  CHECK_FALSE(interrupt_requested());
  CHECK(interrupt_signal() == 0);
  CHECK(cli::exit_code_of(Status::interrupted) == 130);  // request_interrupt() or no signal: SIGINT's code
  CHECK(cli::exit_code_of(Status::completed) == 0);
  CHECK(cli::exit_code_of(Status::time_limit) == 0);

  install_interrupt_handler();
  REQUIRE(std::raise(SIGTERM) == 0);  // the handler runs before raise returns
  CHECK(interrupt_requested());
  CHECK(interrupt_signal() == SIGTERM);
  CHECK(interrupt_exit_code() == 143);
  CHECK(cli::exit_code_of(Status::interrupted) == 143);
  // the handler put both signals back to their default action: a second one of either kind
  // would end the process
  CHECK(std::signal(SIGTERM, SIG_DFL) == SIG_DFL);
  CHECK(std::signal(SIGINT, SIG_DFL) == SIG_DFL);
  clear_interrupt();
  CHECK_FALSE(interrupt_requested());
  CHECK(interrupt_signal() == 0);

  install_interrupt_handler();
  REQUIRE(std::raise(SIGINT) == 0);
  CHECK(interrupt_signal() == SIGINT);
  CHECK(interrupt_exit_code() == 130);
  // a later signal (here with the handler put back) does not replace the first one's number
  install_interrupt_handler();
  REQUIRE(std::raise(SIGTERM) == 0);
  CHECK(interrupt_signal() == SIGINT);
  CHECK(interrupt_exit_code() == 130);
  clear_interrupt();
  request_interrupt();  // from code: no signal
  CHECK(interrupt_requested());
  CHECK(interrupt_signal() == 0);
  CHECK(interrupt_exit_code() == 130);
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
