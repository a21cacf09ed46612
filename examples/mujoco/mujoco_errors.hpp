// examples/mujoco/mujoco_errors.hpp - MuJoCo's errors and warnings made safe for a library.
//
// MuJoCo's own defaults are unsafe in a library: its error handler waits for Enter and exits,
// and warnings go to MUJOCO_LOG.TXT in the working directory. install_handlers() (called by every
// loader) turns an error into a MujocoError exception carrying MuJoCo's message and keeps the last
// warning in memory (last_mujoco_warning()). A step that MuJoCo had to rescue (a diverged state it
// reset, a full contact or constraint buffer) is reported to a SimulationLog.
#pragma once

#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kspin_mujoco {

static_assert(mjVERSION_HEADER >= 220 && mjVERSION_HEADER < 230,
              "kspin's MuJoCo adapter targets the MuJoCo 2.2 C API (Debian's libmujoco-dev 2.2.2): its VFS calls "
              "(mj_makeEmptyFileVFS) and fixed contact buffers changed in 2.3 and 3.x");

// An error raised inside MuJoCo (mju_error): its message, e.g. "mj_stackAlloc: insufficient memory".
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace detail {
inline thread_local std::string last_warning;  // the text of the last MuJoCo warning on this thread
inline std::atomic<std::int64_t> warning_count{0};

[[noreturn]] inline void throw_mujoco_error(const char* message) {
  // Thrown through MuJoCo's C frames (x86-64 code has unwind tables; MuJoCo's own XML compiler
  // installs a throwing handler the same way). tests/mujoco checks that mj_step unwinds cleanly.
  throw MujocoError(std::string("MuJoCo error: ") + message);
}
inline void keep_warning(const char* message) {
  last_warning = message;
  ++warning_count;
}
}  // namespace detail

// Installs kspin's error and warning handlers (process-wide function pointers of MuJoCo): once,
// before any model is loaded; every loader calls it.
inline void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = detail::throw_mujoco_error;
    mju_user_warning = detail::keep_warning;
  });
}

// The text of the last MuJoCo warning raised on this thread (after install_handlers()).
inline const std::string& last_mujoco_warning() { return detail::last_warning; }

// Where a simulation event happened: the seed of the environment copy's stream (its seeded reset)
// and how many steps that stream had taken. The simulation is deterministic, so an event replayed
// after a resume from a checkpoint has the key of the event it repeats.
struct StreamPosition {
  std::uint64_t stream_seed = 0;
  std::int64_t stream_step = 0;
};

// What a run's environments report: steps ended because MuJoCo reset a diverged state or ran out
// of contact/constraint buffer. Shared by every copy of one MujocoParameters (thread safe); with a
// file, each event is also appended there as a line (the program points it at <out>/).
struct SimulationLog {
  std::mutex mutex;
  std::int64_t bad_state_resets = 0;  // mjWARN_BADQPOS / BADQVEL / BADQACC
  std::int64_t buffer_overflows = 0;  // mjWARN_CONTACTFULL / CNSTRFULL
  std::filesystem::path file;         // empty: not written
  bool echo = true;                   // also print each event on stderr

  void report(const std::string& task, bool bad_state, double time, std::int64_t episode_step,
              const StreamPosition& at, const std::string& message) {
    std::ostringstream line;
    line << task << ": episode step " << episode_step << ", simulation time " << time << ": "
         << (bad_state ? "MuJoCo reset a diverged state" : "MuJoCo ran out of contact or constraint buffer")
         << "; the episode ends here. MuJoCo: " << message << " [stream " << at.stream_seed << " step "
         << at.stream_step << "]\n";
    std::lock_guard guard(mutex);
    (bad_state ? bad_state_resets : buffer_overflows) += 1;
    if (echo) std::fputs(("kspin-mujoco: " + line.str()).c_str(), stderr);
    if (file.empty()) return;
    std::ofstream out(file, std::ios::app);
    out << line.str();
  }
  std::int64_t total() {
    std::lock_guard guard(mutex);
    return bad_state_resets + buffer_overflows;
  }
};

// The number of distinct events in a log file that SimulationLog wrote: a run killed after a
// checkpoint and resumed appends the events it replays a second time, with the same stream key,
// so this count equals that of an uninterrupted run. A line without a key (written before events
// were keyed) counts once per line. A missing file has none.
inline std::int64_t count_logged_events(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::set<std::string> keys;
  std::int64_t unkeyed = 0;
  for (std::string line; std::getline(in, line);) {
    const std::size_t key = line.rfind(" [stream ");
    if (key == std::string::npos) {
      ++unkeyed;
    } else {
      keys.insert(line.substr(key));
    }
  }
  return unkeyed + static_cast<std::int64_t>(keys.size());
}

}  // namespace kspin_mujoco
