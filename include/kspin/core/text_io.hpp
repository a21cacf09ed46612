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

// Writes `text` to `path`, replacing the file. std::runtime_error "<path>: <what>" on failure.
inline void write_text_file(const std::filesystem::path& path, std::string_view text,
                            std::string_view what = "cannot open the file for writing") {
  const std::string name = path.string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail_io(name, what);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) fail_io(name, what, ": write error");
}

// Writes `text` to "<path>.tmp" and renames it onto `path`, so a reader (or a run killed
// mid-write) sees the old file or the new one, never half of one.
inline void write_text_file_atomically(const std::filesystem::path& path, std::string_view text,
                                       std::string_view what = "cannot open the file for writing") {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  write_text_file(temporary, text, what);
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) fail_io(path.string(), "cannot rename the file into place (", error.message(), ")");
}

}  // namespace kspin::detail
