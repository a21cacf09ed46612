// libFuzzer's entry point for every target (targets.hpp); KSPIN_FUZZ_TARGET in the environment
// names the one to run:  KSPIN_FUZZ_TARGET=qubo_qbsolv build-fuzz/tests/fuzz/kspin_fuzz corpus/...
// (bench/fuzz_campaign.sh runs them all).
#include "targets.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace {
kspin::fuzz::Target chosen = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("KSPIN_FUZZ_TARGET");
  chosen = name ? kspin::fuzz::find_target(name) : nullptr;
  if (chosen == nullptr) {
    std::fprintf(stderr, "kspin_fuzz: set KSPIN_FUZZ_TARGET to one of:");
    for (const kspin::fuzz::NamedTarget& t : kspin::fuzz::all_targets()) std::fprintf(stderr, " %s", t.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    chosen(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::invalid_argument&) {
    // bad input, refused by name
  }
  return 0;  // any other exception escapes: libFuzzer reports it as a crash
}
