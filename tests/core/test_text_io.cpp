// Tests for kspin/core/text_io.hpp: whole-file reads and writes (replaced atomically), their
// errors, and fail_at.
#include "support/helpers.hpp"

#include <kspin/core/text_io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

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
