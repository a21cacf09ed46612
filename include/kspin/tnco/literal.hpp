// kspin/tnco/literal.hpp - nested Python / JSON literals of integers, [1, 2], (3, 4),
// [(0, 1), (2, 0)], [[1], []]: the reader of RLSolver lists, einsum shapes and path files.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/text_scan.hpp"

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace kspin::tnco {

namespace detail {

// A nested Python / JSON literal of integers: [1, 2], (3, 4), [(0, 1), (2, 0)], [[1], []].
struct LiteralNode {
  bool is_sequence = false;
  long long value = 0;
  std::vector<LiteralNode> items;
  std::size_t line = 1;
};

// Parses such literals from a text, tracking the line; '#' starts a comment (Python).
class LiteralParser {
 public:
  LiteralParser(std::string_view text, std::string_view source, std::size_t first_line = 1)
      : text_(text), source_(source), line_(first_line) {}

  LiteralNode parse_one() {
    skip_space();
    LiteralNode node = parse_value(0);
    skip_space();
    if (position_ < text_.size())
      fail_at(source_, line_, "unexpected ", quoted_excerpt(text_.substr(position_, 20)), " after the list");
    return node;
  }

 private:
  void skip_space() {
    while (position_ < text_.size()) {
      const char c = text_[position_];
      if (c == '\n') {
        ++line_;
      } else if (c == '#') {
        while (position_ < text_.size() && text_[position_] != '\n') ++position_;
        continue;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
        return;
      }
      ++position_;
    }
  }

  LiteralNode parse_value(int depth) {
    if (depth > 64) fail_at(source_, line_, "lists nested more than 64 deep");
    if (position_ == text_.size()) fail_at(source_, line_, "the text ends where a number or a list was expected");
    LiteralNode node;
    node.line = line_;
    const char c = text_[position_];
    if (c == '[' || c == '(') {
      const char close = c == '[' ? ']' : ')';
      node.is_sequence = true;
      ++position_;
      while (true) {
        skip_space();
        if (position_ == text_.size()) fail_at(source_, line_, "the text ends inside a list (a missing '", std::string(1, close), "')");
        if (text_[position_] == close) {
          ++position_;
          return node;
        }
        node.items.push_back(parse_value(depth + 1));
        skip_space();
        if (position_ == text_.size()) fail_at(source_, line_, "the text ends inside a list (a missing '", std::string(1, close), "')");
        if (text_[position_] == ',') {
          ++position_;
        } else if (text_[position_] != close) {
          fail_at(source_, line_, "expected ',' or '", std::string(1, close), "', found ",
                  quoted_excerpt(text_.substr(position_, 20)));
        }
      }
    }
    std::size_t end = position_;
    if (end < text_.size() && (text_[end] == '-' || text_[end] == '+')) ++end;
    while (end < text_.size() && text_[end] >= '0' && text_[end] <= '9') ++end;
    const std::string_view token = text_.substr(position_, end - position_);
    const char* first = token.data() + (token.starts_with('+') ? 1 : 0);
    const auto [stop, error] = std::from_chars(first, token.data() + token.size(), node.value);
    if (token.empty() || stop != token.data() + token.size() || error != std::errc()) {
      std::size_t word = position_;
      while (word < text_.size() && text_[word] != ',' && text_[word] != ']' && text_[word] != ')' &&
             text_[word] != ' ' && text_[word] != '\n')
        ++word;
      fail_at(source_, line_, "expected an integer or a list, found ",
              quoted_excerpt(text_.substr(position_, std::max(word, position_ + 1) - position_)),
              error == std::errc::result_out_of_range ? " (out of range)" : "");
    }
    position_ = end;
    return node;
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t line_;
  std::size_t position_ = 0;
};

inline LiteralNode parse_literal(std::string_view text, std::string_view source, std::size_t first_line = 1) {
  return LiteralParser(text, source, first_line).parse_one();
}

}  // namespace detail

}  // namespace kspin::tnco
