// kspin/rl/algo/checkpoint.hpp - the whole state of a training run in one file, so that a run
// killed midway resumes and ends exactly where the uninterrupted run would have.
//
// A checkpoint is a sequence of named records. The writer and the reader walk the state in the
// same order (one save/load function pair per algorithm); the reader checks every name, type and
// size, so a file of another algorithm, version or configuration is refused with a message
// instead of being misread. Format: the line "kspin-checkpoint <version> <kind>\n", then records
// [name length u32][name][type u8][rows i64][cols i64][payload], then the end marker "end".
// Payloads are raw host-endian bytes: a checkpoint is meant to be resumed on the machine that
// wrote it. Files are written to "<path>.tmp" and renamed, so a kill never leaves half a file.
//
// Errors: a file that cannot be created, opened, read or written raises std::runtime_error
// (detail::fail_io); a file of another kind or version, a record of another name, type or shape,
// or a truncated file raises std::invalid_argument (bad input: it names the file and the record).
// Writer and reader hold their open file (they are not copyable); each belongs to one thread.
#pragma once

#include "kspin/rl/common.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>

namespace kspin::rl {

inline constexpr int checkpoint_version = 1;

namespace detail {
enum class RecordType : std::uint8_t { f64 = 1, f32 = 2, i64 = 3, bytes = 4 };
template <class S> constexpr RecordType record_type() {
  if constexpr (std::is_same_v<S, double>) return RecordType::f64;
  else if constexpr (std::is_same_v<S, float>) return RecordType::f32;
  else if constexpr (std::is_same_v<S, std::int64_t>) return RecordType::i64;
  else return RecordType::bytes;
}
}  // namespace detail

class CheckpointWriter {
 public:
  CheckpointWriter(const std::string& path, const std::string& kind) : path_(path), temporary_(path + ".tmp") {
    out_.open(temporary_, std::ios::binary | std::ios::trunc);
    if (!out_) detail::fail_io(temporary_, "cannot write the checkpoint");
    const std::string header = "kspin-checkpoint " + std::to_string(checkpoint_version) + " " + kind + "\n";
    out_.write(header.data(), static_cast<std::streamsize>(header.size()));
  }
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  ~CheckpointWriter() {
    if (!committed_) {
      out_.close();
      std::error_code ignored;
      std::filesystem::remove(temporary_, ignored);
    }
  }

  template <class Derived> void write(const std::string& name, const Eigen::DenseBase<Derived>& values) {
    using S = typename Derived::Scalar;
    const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> plain = values;
    record(name, detail::record_type<S>(), plain.rows(), plain.cols(), plain.data(), sizeof(S) * plain.size());
  }
  void write(const std::string& name, double value) { record(name, detail::RecordType::f64, 1, 1, &value, sizeof value); }
  void write(const std::string& name, std::int64_t value) { record(name, detail::RecordType::i64, 1, 1, &value, sizeof value); }
  void write(const std::string& name, std::uint64_t value) {
    record(name, detail::RecordType::i64, 1, 1, &value, sizeof value);
  }
  void write(const std::string& name, bool value) {
    const std::int64_t v = value ? 1 : 0;
    write(name, v);
  }
  // A trivially copyable struct (an environment State, an Rng) as bytes.
  template <class T>
    requires(std::is_trivially_copyable_v<T> && !std::is_arithmetic_v<T>)
  void write_bytes(const std::string& name, const T& value) {
    record(name, detail::RecordType::bytes, 1, static_cast<Index>(sizeof(T)), &value, sizeof(T));
  }
  template <class T> void write_bytes(const std::string& name, const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>,
                  "kspin: a checkpointed vector needs trivially copyable elements (an environment State of plain "
                  "numbers); give the type its own save/load otherwise");
    record(name, detail::RecordType::bytes, static_cast<Index>(values.size()), static_cast<Index>(sizeof(T)),
           values.data(), sizeof(T) * values.size());
  }

  // Flushes and renames the file into place.
  void commit() {
    const std::uint32_t end = 0;
    out_.write(reinterpret_cast<const char*>(&end), sizeof end);
    out_.write("end", 3);
    out_.close();
    if (out_.fail()) detail::fail_io(temporary_, "writing the checkpoint failed");
    std::error_code error;
    std::filesystem::rename(temporary_, path_, error);
    if (error) detail::fail_io(path_, "cannot move the checkpoint into place (", error.message(), ")");
    committed_ = true;
  }

 private:
  void record(const std::string& name, detail::RecordType type, Index rows, Index cols, const void* data,
              std::size_t bytes) {
    const std::uint32_t length = static_cast<std::uint32_t>(name.size());
    const std::uint8_t tag = static_cast<std::uint8_t>(type);
    const std::int64_t r = rows, c = cols;
    out_.write(reinterpret_cast<const char*>(&length), sizeof length);
    out_.write(name.data(), static_cast<std::streamsize>(name.size()));
    out_.write(reinterpret_cast<const char*>(&tag), sizeof tag);
    out_.write(reinterpret_cast<const char*>(&r), sizeof r);
    out_.write(reinterpret_cast<const char*>(&c), sizeof c);
    if (bytes > 0) out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  }

  std::string path_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

class CheckpointReader {
 public:
  CheckpointReader(const std::string& path, const std::string& kind) : path_(path) {
    in_.open(path, std::ios::binary);
    if (!in_) detail::fail_io(path_, "cannot open the checkpoint");
    in_.seekg(0, std::ios::end);
    file_size_ = static_cast<std::int64_t>(in_.tellg());
    in_.seekg(0, std::ios::beg);
    check_read();
    std::string header;
    std::getline(in_, header);
    const std::string expected = "kspin-checkpoint " + std::to_string(checkpoint_version) + " " + kind;
    detail::require(header == expected, path_, "not a checkpoint of this kind and version: expected '", expected,
                    "', found '", header.substr(0, 80), "'");
  }

  template <class S> void read(const std::string& name, Matrix<S>& values, Index rows, Index cols) {
    expect(name, detail::record_type<S>(), rows, cols);
    values.resize(rows, cols);
    payload(values.data(), sizeof(S) * static_cast<std::size_t>(values.size()));
  }
  template <class S> void read(const std::string& name, Vector<S>& values, Index size) {
    expect(name, detail::record_type<S>(), size, 1);
    values.resize(size);
    payload(values.data(), sizeof(S) * static_cast<std::size_t>(size));
  }
  // Fills a fixed-size block (a view into existing storage) of the shape it already has.
  template <class Derived> void read_into(const std::string& name, Eigen::DenseBase<Derived>& block) {
    using S = typename Derived::Scalar;
    Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> plain(block.rows(), block.cols());
    expect(name, detail::record_type<S>(), block.rows(), block.cols());
    payload(plain.data(), sizeof(S) * static_cast<std::size_t>(plain.size()));
    block = plain;
  }
  void read(const std::string& name, double& value) {
    expect(name, detail::RecordType::f64, 1, 1);
    payload(&value, sizeof value);
  }
  void read(const std::string& name, std::int64_t& value) {
    expect(name, detail::RecordType::i64, 1, 1);
    payload(&value, sizeof value);
  }
  void read(const std::string& name, std::uint64_t& value) {
    expect(name, detail::RecordType::i64, 1, 1);
    payload(&value, sizeof value);
  }
  void read(const std::string& name, bool& value) {
    std::int64_t v = 0;
    read(name, v);
    detail::require(v == 0 || v == 1, path_, "record '", name, "' is not a boolean");
    value = v == 1;
  }
  template <class T>
    requires(std::is_trivially_copyable_v<T> && !std::is_arithmetic_v<T>)
  void read_bytes(const std::string& name, T& value) {
    expect(name, detail::RecordType::bytes, 1, static_cast<Index>(sizeof(T)));
    payload(&value, sizeof(T));
  }
  template <class T> void read_bytes(const std::string& name, std::vector<T>& values, Index count) {
    static_assert(std::is_trivially_copyable_v<T>, "kspin: a checkpointed vector needs trivially copyable elements");
    expect(name, detail::RecordType::bytes, count, static_cast<Index>(sizeof(T)));
    values.resize(static_cast<std::size_t>(count));
    payload(values.data(), sizeof(T) * values.size());
  }
  // The number of rows of the next record (a variable-length vector's size), without consuming it.
  Index peek_rows(const std::string& name) {
    const std::streampos at = in_.tellg();
    const Header h = header();
    in_.seekg(at);
    detail::require(h.name == name, path_, "expected record '", name, "', found '", h.name, "'");
    return h.rows;
  }
  // Whether the next record is called `name`, without consuming it: for a record that checkpoints
  // of an older version of a program lack.
  bool next_record_is(const std::string& name) {
    const std::streampos at = in_.tellg();
    std::uint32_t length = 0;
    in_.read(reinterpret_cast<char*>(&length), sizeof length);
    std::string found(in_ && length < 256 ? length : 0, '\0');
    in_.read(found.data(), static_cast<std::streamsize>(found.size()));
    const bool match = static_cast<bool>(in_) && found == name;
    check_read();
    in_.clear();
    in_.seekg(at);
    return match;
  }
  // Checks that every record was read.
  void finish() {
    std::uint32_t length = 1;
    in_.read(reinterpret_cast<char*>(&length), sizeof length);
    char end[3] = {};
    in_.read(end, 3);
    check_read();
    detail::require(in_ && length == 0 && std::memcmp(end, "end", 3) == 0, path_,
                    "the checkpoint has more records than this configuration reads, or is truncated");
    detail::require(in_.peek() == std::char_traits<char>::eof(), path_, "the checkpoint has bytes after its end marker");
  }

 private:
  struct Header {
    std::string name;
    std::uint8_t type = 0;
    std::int64_t rows = 0, cols = 0;
  };
  Header header() {
    Header h;
    std::uint32_t length = 0;
    in_.read(reinterpret_cast<char*>(&length), sizeof length);
    check_read();
    detail::require(in_ && length > 0 && length < 256, path_, "truncated or corrupt checkpoint");
    h.name.resize(length);
    in_.read(h.name.data(), length);
    in_.read(reinterpret_cast<char*>(&h.type), sizeof h.type);
    in_.read(reinterpret_cast<char*>(&h.rows), sizeof h.rows);
    in_.read(reinterpret_cast<char*>(&h.cols), sizeof h.cols);
    check_read();
    detail::require(static_cast<bool>(in_), path_, "truncated checkpoint");
    // The shape is checked against what the file can hold before anything is sized by it (a
    // variable-length record's row count comes from the file: peek_rows).
    detail::require(h.rows >= 0 && h.cols >= 0, path_, "record '", h.name, "' has a negative shape ", h.rows, " x ",
                    h.cols, " (corrupt checkpoint)");
    const std::int64_t element = h.type == static_cast<std::uint8_t>(detail::RecordType::f32)     ? 4
                                 : h.type == static_cast<std::uint8_t>(detail::RecordType::bytes) ? 1
                                                                                                  : 8;
    const std::int64_t left = file_size_ - static_cast<std::int64_t>(in_.tellg());
    const bool fits = h.rows == 0 || h.cols == 0 || (h.cols <= left / element && h.rows <= left / (element * h.cols));
    detail::require(fits, path_, "record '", h.name, "' of shape ", h.rows, " x ", h.cols,
                    " needs more bytes than the file holds (truncated or corrupt checkpoint)");
    return h;
  }
  void expect(const std::string& name, detail::RecordType type, Index rows, Index cols) {
    const Header h = header();
    detail::require(h.name == name, path_, "expected record '", name, "', found '", h.name, "'");
    detail::require(h.type == static_cast<std::uint8_t>(type) && h.rows == rows && h.cols == cols, path_, "record '",
                    name, "' has shape ", h.rows, " x ", h.cols, " (type ", static_cast<int>(h.type), "), expected ",
                    rows, " x ", cols, " (type ", static_cast<int>(type),
                    "): was it written with another configuration?");
  }
  void payload(void* data, std::size_t bytes) {
    if (bytes > 0) in_.read(static_cast<char*>(data), static_cast<std::streamsize>(bytes));
    check_read();
    detail::require(static_cast<bool>(in_), path_, "truncated checkpoint");
  }
  // A read error of the device (not the end of a short file) is an I/O failure.
  void check_read() {
    if (in_.bad()) detail::fail_io(path_, "cannot read the checkpoint");
  }

  std::string path_;
  std::ifstream in_;
  std::int64_t file_size_ = 0;
};

}  // namespace kspin::rl
