// Tests for kspin/core/text_io.hpp: whole-file reads and writes (replaced atomically), their
// errors, and fail_at.
#include "support/helpers.hpp"
#include "support/processes.hpp"

#include <kspin/core/text_io.hpp>

#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

using namespace kspin;
namespace fs = std::filesystem;

TEST_CASE("text io: a file written is read back byte for byte", "[core][io]") {
  const fs::path dir = fs::temp_directory_path() / "kspin-test-text-io";
  fs::create_directories(dir);
  const std::string text("line 1\r\nline 2\n\0 binary", 23);
  detail::write_text_file(dir / "a.txt", text);
  CHECK(detail::read_text_file(dir / "a.txt") == text);
  detail::write_text_file_atomically(dir / "b.txt", "new");
  CHECK(detail::read_text_file(dir / "b.txt") == "new");
  CHECK_FALSE(fs::exists(dir / "b.txt.tmp"));
  detail::write_text_file(dir / "a.txt", "shorter");  // truncates
  CHECK(detail::read_text_file(dir / "a.txt") == "shorter");
  fs::remove_all(dir);
}

TEST_CASE("text io: a write replaces the file atomically, special files in place", "[core][io]") {
  const fs::path dir = fs::temp_directory_path() / "kspin-test-text-io-atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "result.txt";
  detail::write_text_file(file, "old result\n");
  // A hard link keeps the old file's inode: a write in place would change what it reads, a new
  // file renamed onto the name does not.
  fs::create_hard_link(file, dir / "link.txt");
  detail::write_text_file(file, "new result\n");
  CHECK(detail::read_text_file(file) == "new result\n");
  CHECK(detail::read_text_file(dir / "link.txt") == "old result\n");
  CHECK_FALSE(fs::exists(dir / "result.txt.tmp"));
  // Not a regular file: written in place, nothing created beside it.
  REQUIRE_NOTHROW(detail::write_text_file("/dev/null", "discarded"));
  CHECK_FALSE(fs::exists("/dev/null.tmp"));
  // A directory in the way: the error names the file asked for, and no temporary is left.
  fs::create_directories(dir / "taken");
  CHECK_THROWS_WITH(detail::write_text_file(dir / "taken", "x"), Catch::Contains("taken") && !Catch::Contains(".tmp"));
  CHECK_FALSE(fs::exists(dir / "taken.tmp"));
  const fs::path missing = dir / "no-such-folder" / "x.txt";
  CHECK_THROWS_WITH(detail::write_text_file(missing, "x"), Catch::Contains("x.txt: cannot open the file for writing"));
  fs::remove_all(dir);
}

TEST_CASE("text io: a writer killed mid-write leaves the old file or the new one, never a part", "[core][io]") {
  // A child rewrites the file with two 4 MB texts in turn; it is SIGKILLed 12 times at moments
  // spread over its writes (most land while a text is being written to the temporary), and after
  // each kill the file holds one of the two texts whole.
  const fs::path dir = fs::temp_directory_path() / "kspin-test-text-io-kill";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "plan.json";
  const std::string a(4 << 20, 'a'), b(4 << 20, 'b');
  detail::write_text_file(file, a);
  int mid_write = 0;  // kills that left a temporary: they landed between a write and its rename
  for (int kill = 0; kill < 12; ++kill) {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      testing::exit_child_with([&]() -> int {
        for (int k = 0;; ++k) detail::write_text_file(file, k % 2 ? a : b);
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3 + 7 * kill));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    const std::string now = detail::read_text_file(file);
    CHECK((now == a || now == b));
    mid_write += fs::exists(dir / "plan.json.tmp") ? 1 : 0;
  }
  CHECK(mid_write > 0);
  fs::remove_all(dir);
}

TEST_CASE("text io: a full file system (RLIMIT_FSIZE, as ulimit -f) is a clear error, the old file intact",
          "[core][io]") {
  const fs::path dir = fs::temp_directory_path() / "kspin-test-text-io-full";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "cut.txt";
  detail::write_text_file(file, "the old partition\n");
  // Writes past 64 KiB fail with EFBIG, as on a full disk. Exit 0: the error named the file and
  // "write error" and left no temporary; 1: no error; 2: another message.
  const int code = testing::exit_code_with_file_size_limit(64 << 10, [&] {
    try {
      detail::write_text_file(file, std::string(1 << 20, 'x'));
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      const bool named = message.find("cut.txt") != std::string::npos && message.find("write error") != std::string::npos;
      return named && !fs::exists(dir / "cut.txt.tmp") ? 0 : 2;
    }
    return 1;
  });
  CHECK(code == 0);
  CHECK(detail::read_text_file(file) == "the old partition\n");
  CHECK_FALSE(fs::exists(dir / "cut.txt.tmp"));
  fs::remove_all(dir);
}

TEST_CASE("text io: missing files and directories raise runtime_error naming the path", "[core][io]") {
  const fs::path missing = fs::temp_directory_path() / "kspin-no-such-dir" / "x.txt";
  CHECK_THROWS_AS(detail::read_text_file(missing), std::runtime_error);
  CHECK_THROWS_WITH(detail::read_text_file(missing, "cannot open the graph"),
                    Catch::Contains("kspin-no-such-dir") && Catch::Contains("cannot open the graph"));
  CHECK_THROWS_WITH(detail::read_text_file(fs::temp_directory_path()), Catch::Contains("it is a directory"));
  CHECK_THROWS_AS(detail::write_text_file(missing, "x"), std::runtime_error);
}

TEST_CASE("text io: an excerpt of a bad token is quoted and cut after 40 characters", "[core][io]") {
  CHECK(detail::quoted_excerpt("x1") == "'x1'");
  CHECK(detail::quoted_excerpt(std::string(41, 'a')) == "'" + std::string(40, 'a') + "...'");
  // a two-byte character across the 40th byte is left out whole
  CHECK(detail::quoted_excerpt(std::string(39, 'a') + "\xc3\xa9xyz") == "'" + std::string(39, 'a') + "...'");
}

TEST_CASE("text io: fail_at names the source and the line", "[core][io]") {
  REQUIRE_INVALID(detail::fail_at("g.txt", 7, "edge ", 3, " repeats"), "kspin: g.txt:7: edge 3 repeats");
}
