// kspin/core/text_io.hpp - whole-file text reading and writing, and the error of a malformed
// line, for every reader and writer of kspin (graphs, networks, paths, configs, logs).
// Failures follow kspin/core/error.hpp: a file that cannot be opened, read or written raises
// std::runtime_error (fail_io); a malformed line raises std::invalid_argument through fail_at,
// "kspin: <source>:<line>: <what is wrong>".
#pragma once

#include "kspin/core/error.hpp"

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

namespace kspin::detail {

// Throws std::invalid_argument "kspin: <source>:<line>: <parts...>" (line is 1-based).
template <class... Parts> [[noreturn]] void fail_at(std::string_view source, std::size_t line, const Parts&... parts) {
  std::string where(source);
  where += ':';
  where += std::to_string(line);
  fail(where, parts...);
}

// `token` in single quotes for an error message, cut after 40 bytes ("'abc...'"), never inside
// a UTF-8 character.
inline std::string quoted_excerpt(std::string_view token) {
  std::size_t cut = token.size() > 40 ? 40 : token.size();
  while (cut > 0 && cut < token.size() && (static_cast<unsigned char>(token[cut]) & 0xC0) == 0x80) --cut;
  std::string text = "'";
  text.append(token.substr(0, cut));
  if (token.size() > cut) text += "...";
  text += "'";
  return text;
}

// The whole file, byte for byte. std::runtime_error "<path>: <what>" when it cannot be opened
// (a directory cannot) or read.
inline std::string read_text_file(const std::filesystem::path& path,
                                  std::string_view what = "cannot open the file for reading") {
  const std::string name = path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) fail_io(name, what, ": it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_io(name, what);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail_io(name, what, ": read error");
  return text.str();
}

namespace text_io_detail {
// Errors name `name`, the file the caller asked for (not its temporary).
inline void write_in_place(const std::filesystem::path& path, const std::string& name, std::string_view text,
                           std::string_view what) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail_io(name, what);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) fail_io(name, what, ": write error");
}
}  // namespace text_io_detail

// Writes `text` to `path`, replacing the file so that a reader, or a run killed mid-write
// (kill -9, a full disk), sees the old file or the new one, never half of one (issue 26): the
// text goes to "<path>.tmp" in the same folder, is flushed and renamed onto `path`. A path that
// exists and is not a regular file (/dev/stdout, /dev/null, a pipe) is written in place.
// std::runtime_error "<path>: <what>" on failure (the temporary file removed).
inline void write_text_file(const std::filesystem::path& path, std::string_view text,
                            std::string_view what = "cannot open the file for writing") {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    text_io_detail::write_in_place(path, path.string(), text, what);
    return;
  }
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  try {
    text_io_detail::write_in_place(temporary, path.string(), text, what);
  } catch (...) {
    std::filesystem::remove(temporary, error);
    throw;
  }
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    fail_io(path.string(), "cannot rename the file into place (", error.message(), ")");
  }
}

// The same (every write_text_file replaces its file atomically); the name says so where it matters.
inline void write_text_file_atomically(const std::filesystem::path& path, std::string_view text,
                                       std::string_view what = "cannot open the file for writing") {
  write_text_file(path, text, what);
}

}  // namespace kspin::detail
