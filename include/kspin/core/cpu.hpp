// kspin/core/cpu.hpp - instruction sets chosen when the program runs, not when it is built: a hot
// kernel is compiled twice, for the target the user builds for and for AVX2, and a caller picks
// one with detected_simd_level(). kspin's INTERFACE flags carry no -march (a library must not
// decide where its users' binaries run), so this is how a kernel gets 256-bit vectors anyway.
//
// The pattern: the kernel's body is one function marked KSPIN_ALWAYS_INLINE and written with GCC
// vector extensions (which GCC and Clang both compile for any target: pairs of SSE2 operations
// without AVX2, single ymm operations with it); a KSPIN_TARGET_AVX2 wrapper and a plain wrapper
// call it, and each gets the body compiled for its own target.
#pragma once

#include <string_view>

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define KSPIN_HAS_AVX2_DISPATCH 1
#define KSPIN_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define KSPIN_HAS_AVX2_DISPATCH 0
#define KSPIN_TARGET_AVX2
#endif

#if defined(__GNUC__) || defined(__clang__)
#define KSPIN_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define KSPIN_ALWAYS_INLINE inline
#endif

namespace kspin {

// Which compiled form of a dispatched kernel runs.
enum class SimdLevel {
  portable,  // the build's own target (SSE2 on x86-64 without -march)
  avx2,      // 256-bit integer vectors (x86-64 with AVX2, detected at run time)
};

inline std::string_view to_string(SimdLevel level) { return level == SimdLevel::avx2 ? "avx2" : "portable"; }

// Whether this CPU (and this build) can run the AVX2 form.
inline bool cpu_supports(SimdLevel level) {
  if (level == SimdLevel::portable) return true;
#if KSPIN_HAS_AVX2_DISPATCH
  static const bool avx2 = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return avx2;
#else
  return false;
#endif
}

// The best level this CPU runs.
inline SimdLevel detected_simd_level() {
  return cpu_supports(SimdLevel::avx2) ? SimdLevel::avx2 : SimdLevel::portable;
}

}  // namespace kspin
