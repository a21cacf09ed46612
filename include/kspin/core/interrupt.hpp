// kspin/core/interrupt.hpp - Ctrl-C for long runs: an interrupt asks every run_pool task to stop
// (StopToken::stop_requested is true), so a search ends at its next check and returns its best so
// far with Status::interrupted, instead of the process dying with it.
//
// A program calls install_interrupt_handler() before a long run: the first SIGINT or SIGTERM sets
// the flag and restores the default action, so that a second one ends the process at once (the
// way out of a run that does not check). request_interrupt() sets the flag from code (a test, a
// GUI's stop button); clear_interrupt() resets it for the next run. A program that an interrupt
// ended exits with interrupt_exit_code(): 128 + the signal's number, as a shell reports a process
// that the signal killed (130 for SIGINT, 143 for SIGTERM), after writing its best result.
#pragma once

#include <atomic>
#include <csignal>

namespace kspin {

namespace detail {
inline std::atomic<bool>& interrupt_flag() noexcept {
  static std::atomic<bool> flag{false};
  return flag;
}
inline std::atomic<int>& interrupt_signal_number() noexcept {
  static std::atomic<int> number{0};
  return number;
}
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "a signal handler may only touch a lock-free atomic");

extern "C" inline void kspin_interrupt_handler(int signal_number) {
  int none = 0;  // the first signal is the one recorded
  interrupt_signal_number().compare_exchange_strong(none, signal_number, std::memory_order_relaxed);
  interrupt_flag().store(true, std::memory_order_relaxed);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C or SIGTERM ends the process
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace detail

inline bool interrupt_requested() noexcept { return detail::interrupt_flag().load(std::memory_order_relaxed); }
inline void request_interrupt() noexcept { detail::interrupt_flag().store(true, std::memory_order_relaxed); }
inline void clear_interrupt() noexcept {
  detail::interrupt_flag().store(false, std::memory_order_relaxed);
  detail::interrupt_signal_number().store(0, std::memory_order_relaxed);
}

// The signal that set the flag (SIGINT, SIGTERM), or 0 (none yet, or request_interrupt()).
inline int interrupt_signal() noexcept { return detail::interrupt_signal_number().load(std::memory_order_relaxed); }

// The exit status of a program an interrupt ended: 128 + interrupt_signal() (130 for SIGINT, 143
// for SIGTERM; 130 when request_interrupt() set the flag).
inline int interrupt_exit_code() noexcept {
  const int signal_number = interrupt_signal();
  return 128 + (signal_number > 0 ? signal_number : SIGINT);
}

// SIGINT and SIGTERM set the flag once, as described above.
inline void install_interrupt_handler() {
  (void)detail::interrupt_flag();  // constructed here, not first inside the handler
  (void)detail::interrupt_signal_number();
  std::signal(SIGINT, detail::kspin_interrupt_handler);
  std::signal(SIGTERM, detail::kspin_interrupt_handler);
}

}  // namespace kspin
