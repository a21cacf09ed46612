// Test support: the allocation probe. Include it FIRST and in ONE source file of an executable of
// its own: it makes Eigen throw on heap allocation (EIGEN_RUNTIME_NO_MALLOC) and replaces the global
// operator new to count calls. allocations_of(f) runs f once to warm up, then again under the probe,
// and returns the number of operator new calls (an Eigen allocation throws EigenAllocation).
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC
#if defined(__GNUC__) && !defined(__clang__)
// GCC flags free() in a replacement operator delete as "mismatched" with the library's new.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
#include <cstdlib>
#include <new>
#include <stdexcept>

struct EigenAllocation : std::runtime_error {
  using std::runtime_error::runtime_error;
};
#define eigen_assert(condition)                                                        \
  do {                                                                                 \
    if (!(condition)) throw EigenAllocation("Eigen assertion failed: " #condition);    \
  } while (false)

#include "support/helpers.hpp"

#include <catch2/catch.hpp>

namespace {
bool counting = false;
std::size_t news = 0;
}  // namespace

// AddressSanitizer owns operator new/delete; replacing them under it breaks its bookkeeping, so a
// sanitized build checks Eigen's allocations only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool counts_operator_new = false;
#else
constexpr bool counts_operator_new = true;
void* operator new(std::size_t size) {
  if (counting) ++news;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {
// Calls f once to warm up, then again with Eigen allocation forbidden and operator new counted.
template <class F> std::size_t allocations_of(F&& f) {
  f();
  news = 0;
  counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  try {
    f();
  } catch (...) {
    Eigen::internal::set_is_malloc_allowed(true);
    counting = false;
    throw;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  counting = false;
  return news;
}
}  // namespace

