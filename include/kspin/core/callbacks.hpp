// kspin/core/callbacks.hpp - the one callback style of kspin. A run (an optimizer, the Max-Cut
// solver, the RL runner) takes `callbacks...` after its arguments; each callback is any object
// with one or more of three hooks, found at compile time (none is virtual, none is required):
//     void on_begin(<what the run starts from>);
//     bool on_step(<what the run reports at a step>);   // or void; returning true stops the run
//     void on_end(<the result>, <what the run ends with>);
// Each run documents the arguments of its hooks. These helpers call a hook when the callback has
// it, with exactly those arguments, and do nothing otherwise.
#pragma once

#include <concepts>

namespace kspin::hooks {

template <class C, class... Args>
concept HasOnBegin = requires(C& callback, const Args&... args) { callback.on_begin(args...); };
template <class C, class... Args>
concept HasOnStep = requires(C& callback, const Args&... args) { callback.on_step(args...); };
template <class C, class... Args>
concept HasOnEnd = requires(C& callback, const Args&... args) { callback.on_end(args...); };

// A callback of a run whose hooks take (Begin), (Step) and (End) has at least one of them; each
// run static_asserts it with a message listing its three hooks, so that a callback whose hooks
// take the wrong arguments is an error rather than silently never called.
template <class C, class Begin, class Step, class End>
concept HasAnyHook = HasOnBegin<C, Begin> || HasOnStep<C, Step> || HasOnEnd<C, End>;

template <class C, class... Args> void begin(C& callback, const Args&... args) {
  if constexpr (HasOnBegin<C, Args...>) callback.on_begin(args...);
}

// True when the callback's on_step asks to stop (a void on_step never does).
template <class C, class... Args> bool step(C& callback, const Args&... args) {
  if constexpr (HasOnStep<C, Args...>) {
    if constexpr (std::convertible_to<decltype(callback.on_step(args...)), bool>) {
      return static_cast<bool>(callback.on_step(args...));
    } else {
      callback.on_step(args...);
    }
  }
  return false;
}

template <class C, class... Args> void end(C& callback, const Args&... args) {
  if constexpr (HasOnEnd<C, Args...>) callback.on_end(args...);
}

// A run calls every callback's on_step, none skipped because an earlier one asked to stop:
//     bool stop = false;
//     ((stop = hooks::step(callbacks, info) || stop), ...);

}  // namespace kspin::hooks
