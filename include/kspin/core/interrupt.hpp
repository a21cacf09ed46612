// kspin/core/interrupt.hpp - Ctrl-C for long runs: an interrupt asks every run_pool task to stop
// (StopToken::stop_requested is true), so a search ends at its next check and returns its best so
// far with Status::interrupted, instead of the process dying with it.
//
// A program calls install_interrupt_handler() before a long run: the first SIGINT or SIGTERM sets
// the flag and restores the default action, so that a second one ends the process at once (the
// way out of a run that does not check). request_interrupt() sets the flag from code (a test, a
// GUI's stop button); clear_interrupt() resets it for the next run.
#pragma once

#include <atomic>
#include <csignal>

namespace kspin {

namespace detail {
inline std::atomic<bool>& interrupt_flag() noexcept {
  static std::atomic<bool> flag{false};
  return flag;
}
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");

extern "C" inline void kspin_interrupt_handler(int signal_number) {
  interrupt_flag().store(true, std::memory_order_relaxed);
  std::signal(signal_number, SIG_DFL);  // a second Ctrl-C ends the process
}
}  // namespace detail

inline bool interrupt_requested() noexcept { return detail::interrupt_flag().load(std::memory_order_relaxed); }
inline void request_interrupt() noexcept { detail::interrupt_flag().store(true, std::memory_order_relaxed); }
inline void clear_interrupt() noexcept { detail::interrupt_flag().store(false, std::memory_order_relaxed); }

// SIGINT and SIGTERM set the flag once, as described above.
inline void install_interrupt_handler() {
  (void)detail::interrupt_flag();  // constructed here, not first inside the handler
  std::signal(SIGINT, detail::kspin_interrupt_handler);
  std::signal(SIGTERM, detail::kspin_interrupt_handler);
}

}  // namespace kspin
