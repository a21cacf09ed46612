// Tests for kspin/core/cpu.hpp: the run-time choice of a kernel's compiled form.
#include "support/helpers.hpp"

#include <kspin/core/cpu.hpp>

#include <catch2/catch.hpp>

using namespace kspin;

TEST_CASE("the detected SIMD level is one this CPU runs, and the portable one always is", "[core][cpu]") {
  CHECK(cpu_supports(SimdLevel::portable));
  CHECK(cpu_supports(detected_simd_level()));
  CHECK(detected_simd_level() == (cpu_supports(SimdLevel::avx2) ? SimdLevel::avx2 : SimdLevel::portable));
#if !KSPIN_HAS_AVX2_DISPATCH
  CHECK_FALSE(cpu_supports(SimdLevel::avx2));
#endif
  CHECK(to_string(SimdLevel::portable) == "portable");
  CHECK(to_string(SimdLevel::avx2) == "avx2");
}
