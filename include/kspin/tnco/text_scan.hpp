// kspin/tnco/text_scan.hpp - what the text readers of kspin/tnco share: UTF-8 code points
// decoded and encoded (einsum symbols, JSON strings), and a short quote of the text for errors.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"

#include <string>
#include <string_view>

namespace kspin::tnco {

namespace detail {

inline void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// Decodes the UTF-8 code point at text[position] and moves position past it; false (position
// unchanged) for a malformed sequence: a stray continuation byte, a truncated sequence, an
// overlong form, a surrogate or a value above U+10FFFF.
inline bool next_code_point(std::string_view text, std::size_t& position, char32_t& c) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(position);
  std::size_t length = 0;
  char32_t value = 0, minimum = 0;
  if (lead < 0x80) {
    c = lead;
    ++position;
    return true;
  } else if ((lead & 0xE0) == 0xC0) {
    length = 2, value = lead & 0x1F, minimum = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, value = lead & 0x0F, minimum = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, value = lead & 0x07, minimum = 0x10000;
  } else {
    return false;
  }
  if (position + length > text.size()) return false;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(position + k) & 0xC0) != 0x80) return false;
    value = (value << 6) | (byte(position + k) & 0x3F);
  }
  if (value < minimum || value > 0x10FFFF || (value >= 0xD800 && value <= 0xDFFF)) return false;
  c = value;
  position += length;
  return true;
}

inline bool valid_utf8(std::string_view text) {
  for (std::size_t p = 0; p < text.size();) {
    char32_t c = 0;
    if (!next_code_point(text, p, c)) return false;
  }
  return true;
}

}  // namespace detail

}  // namespace kspin::tnco
