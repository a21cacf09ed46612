// The fuzz targets of kspin's readers (issue 26). A target reads the bytes as one input of its
// reader and, where they parse, checks what it got: a round trip (write, read again) gives the
// same object, a derived value agrees with a recount. Bad input that the reader refuses with
// std::invalid_argument is the reader doing its job; anything else - another exception, a crash,
// a sanitizer report or a failed KSPIN_FUZZ_CHECK - is a finding.
//
// The same targets run two ways: libfuzzer.cpp (clang, -fsanitize=fuzzer, KSPIN_FUZZ=ON) for
// campaigns, and replay.cpp, which ctest runs on every file of corpus/<target>/ in the ordinary
// builds, so that each finding, once a corpus file, is checked on every CI run.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::fuzz {

using Target = void (*)(std::string_view bytes);

// A target whose inputs are hard to write by hand (a binary checkpoint) also makes its seed:
// `kspin_fuzz_replay --write-seed TARGET FILE` writes it (the corpus file came from there).
using SeedMaker = std::string (*)();

struct NamedTarget {
  const char* name;
  Target run;
  SeedMaker make_seed = nullptr;
};

[[noreturn]] inline void finding(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "kspin fuzz finding: %s (%s:%d)\n", condition, file, line);
  std::abort();
}

// Runs `step`, which writes what a reader gave and reads it back (or recounts what it accepted):
// a std::invalid_argument there is kspin refusing its own output, a finding, not bad input refused.
template <class Step> decltype(auto) own_output(Step&& step) {
  try {
    return step();
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "kspin fuzz finding: kspin refused its own output: %s\n", error.what());
    std::abort();
  }
}

// The targets of each family (maxcut_targets.cpp, tnco_targets.cpp, rl_targets.cpp).
void add_maxcut_targets(std::vector<NamedTarget>& targets);
void add_tnco_targets(std::vector<NamedTarget>& targets);
void add_rl_targets(std::vector<NamedTarget>& targets);
#ifdef KSPIN_FUZZ_MUJOCO
void add_mujoco_targets(std::vector<NamedTarget>& targets);  // mujoco_targets.cpp, where MuJoCo is
#endif

inline const std::vector<NamedTarget>& all_targets() {
  static const std::vector<NamedTarget> targets = [] {
    std::vector<NamedTarget> t;
    add_maxcut_targets(t);
    add_tnco_targets(t);
    add_rl_targets(t);
#ifdef KSPIN_FUZZ_MUJOCO
    add_mujoco_targets(t);
#endif
    return t;
  }();
  return targets;
}

inline const NamedTarget* find_named_target(std::string_view name) {
  for (const NamedTarget& t : all_targets())
    if (name == t.name) return &t;
  return nullptr;
}
inline Target find_target(std::string_view name) {
  const NamedTarget* t = find_named_target(name);
  return t ? t->run : nullptr;
}

}  // namespace kspin::fuzz

#define KSPIN_FUZZ_CHECK(condition) \
  ((condition) ? (void)0 : ::kspin::fuzz::finding(#condition, __FILE__, __LINE__))
