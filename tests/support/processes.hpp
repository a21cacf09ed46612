// Test support for crash-safety tests (POSIX): code run in a forked child under a file-size limit.
#pragma once

#include <csignal>
#include <cstdint>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace kspin::testing {

// In a forked child: exits with body()'s code, or 3 if it throws, so the child never returns
// into the test framework that forked it.
template <class Body> [[noreturn]] void exit_child_with(Body&& body) {
  try {
    ::_exit(body());
  } catch (...) {
    ::_exit(3);
  }
}

// Runs body() (returning an exit code) in a forked child whose files may grow to `bytes` at most
// (RLIMIT_FSIZE, what `ulimit -f` sets) with SIGXFSZ ignored, so that a write past the limit fails
// with EFBIG as on a full disk, and returns the child's exit code (-1: it did not exit normally).
// The limit stays in the child.
template <class Body> int exit_code_with_file_size_limit(std::uint64_t bytes, Body&& body) {
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{static_cast<rlim_t>(bytes), static_cast<rlim_t>(bytes)};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    exit_child_with(body);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace kspin::testing
