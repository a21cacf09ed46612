// Tests for kspin/core/worker_pool.hpp: which tasks run, the stop, the time limit and errors.
#include <kspin/core/worker_pool.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace kspin;

TEST_CASE("worker pool: every index below the task limit runs once, on any thread count", "[core][pool]") {
  for (const int threads : {1, 2, 5}) {
    std::mutex mutex;
    std::vector<std::int64_t> seen;
    const Stopwatch clock;
    const PoolReport report = run_pool(PoolOptions{threads, 37}, clock, [&](std::int64_t index, const StopToken&) {
      std::lock_guard lock(mutex);
      seen.push_back(index);
    });
    std::sort(seen.begin(), seen.end());
    REQUIRE(seen.size() == 37);
    for (std::size_t k = 0; k < seen.size(); ++k) CHECK(seen[k] == static_cast<std::int64_t>(k));
    CHECK(report.tasks_started == 37);
    CHECK(report.tasks_finished == 37);
    CHECK_FALSE(report.stop_requested);
    CHECK_FALSE(report.time_limit_reached);
  }
}

TEST_CASE("worker pool: a task returning true stops the pool; no later index starts", "[core][pool]") {
  std::atomic<std::int64_t> highest{-1};
  const Stopwatch clock;
  const PoolReport report = run_pool(PoolOptions{1, 100}, clock, [&](std::int64_t index, const StopToken&) {
    highest = index;
    return index == 4;
  });
  CHECK(highest == 4);
  CHECK(report.tasks_started == 5);
  CHECK(report.stop_requested);
}

TEST_CASE("worker pool: the time limit ends an unbounded pool, task 0 always runs", "[core][pool]") {
  const Stopwatch clock;
  std::atomic<std::int64_t> runs{0};
  const PoolReport report = run_pool(PoolOptions{2, 0, 0.05}, clock, [&](std::int64_t, const StopToken& token) {
    ++runs;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    CHECK(token.elapsed_s() >= 0);
  });
  CHECK(report.time_limit_reached);
  CHECK(report.tasks_started == runs);
  CHECK(runs >= 2);
  // a limit that has passed before the pool starts still runs task 0, and only it
  std::atomic<std::int64_t> late{0};
  const PoolReport expired = run_pool(PoolOptions{2, 0, 1e-9}, clock, [&](std::int64_t index, const StopToken& token) {
    CHECK(index == 0);
    CHECK(token.deadline_passed());
    ++late;
  });
  CHECK(late == 1);
  CHECK(expired.time_limit_reached);
}

TEST_CASE("worker pool: an error stops the other tasks at once and the lowest index's error is rethrown",
          "[core][pool]") {
  const Stopwatch clock;
  std::atomic<bool> long_task_saw_stop{false};
  // Task 0 waits (up to 30 s, far beyond the test) for the stop that task 1's error must raise.
  const auto run = [&] {
    run_pool(PoolOptions{2, 2}, clock, [&](std::int64_t index, const StopToken& token) {
      if (index == 1) throw std::runtime_error("task 1 failed");
      while (!token.stop_requested() && token.elapsed_s() < 30) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      long_task_saw_stop = token.stop_requested();
    });
  };
  CHECK_THROWS_WITH(run(), "task 1 failed");
  CHECK(long_task_saw_stop);
  CHECK(clock.elapsed_s() < 30);

  // Several failures: the lowest index wins whatever the timing; no task starts after an error.
  std::atomic<std::int64_t> started_after{0};
  const auto many = [&] {
    run_pool(PoolOptions{3, 1000}, clock, [&](std::int64_t index, const StopToken& token) {
      if (token.stop_requested()) ++started_after;
      if (index >= 2 && index <= 4) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10 * (5 - index)));  // index 4 throws first
        throw std::invalid_argument("task " + std::to_string(index));
      }
    });
  };
  CHECK_THROWS_WITH(many(), "task 2");
  // A worker may have taken its next index just before the first error: at most one such task
  // per worker (of the 1000, about 995 would start if the pool went on).
  CHECK(started_after.load() <= 3);
}

TEST_CASE("worker pool: request_stop from inside a task is seen by the others", "[core][pool]") {
  const Stopwatch clock;
  std::atomic<bool> saw{false};
  const PoolReport report = run_pool(PoolOptions{2, 2}, clock, [&](std::int64_t index, const StopToken& token) {
    if (index == 1) {
      token.request_stop();
      return;
    }
    while (!token.stop_requested() && token.elapsed_s() < 30) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    saw = token.stop_requested();
  });
  CHECK(saw);
  CHECK(report.stop_requested);
  CHECK(report.tasks_finished == 2);
}

TEST_CASE("worker pool: an interrupt stops the running tasks, starts no new one, and task 0 always runs", "[core][pool]") {
  // Before the run: task 0 alone, which sees the stop at once.
  request_interrupt();
  std::atomic<int> ran{0};
  bool saw_stop = false;
  const Stopwatch clock;
  PoolReport report = run_pool(PoolOptions{2, 10}, clock, [&](std::int64_t index, const StopToken& token) {
    ++ran;
    if (index == 0) saw_stop = token.stop_requested();
  });
  clear_interrupt();
  CHECK(ran == 1);
  CHECK(saw_stop);
  CHECK(report.interrupted);
  CHECK_FALSE(report.stop_requested);  // not a task's request
  // During the run (as a signal handler would): the running tasks end at their next check.
  ran = 0;
  report = run_pool(PoolOptions{2, 1000}, clock, [&](std::int64_t index, const StopToken& token) {
    ++ran;
    if (index == 3) request_interrupt();
    while (index >= 3 && !token.stop_requested()) std::this_thread::yield();
  });
  CHECK(interrupt_requested());
  clear_interrupt();
  CHECK(report.interrupted);
  CHECK(ran <= 5);  // indices 0..3, and at most one started by the other thread meanwhile
  CHECK_FALSE(interrupt_requested());
  CHECK_FALSE(run_pool(PoolOptions{1, 3}, clock, [](std::int64_t, const StopToken&) {}).interrupted);
}
