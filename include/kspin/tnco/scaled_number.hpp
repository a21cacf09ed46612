// kspin/tnco/scaled_number.hpp - non-negative numbers of any size: a double mantissa times 2^e
// with a 64-bit exponent. Contraction costs are sums of products of index dimensions; a
// 20000-core tensor train already costs about 2^20000 flops, past double (2^1024) and long
// double (2^16384). Products and sums keep double's relative precision (exact while the
// mantissa's 53 bits suffice, as for all powers of two), and log10/log2 come out without overflow.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace kspin::tnco {

class ScaledNumber {
 public:
  ScaledNumber() = default;
  // A finite value >= 0.
  explicit ScaledNumber(double value) { set(value, 0); }
  // 2^exponent exactly.
  static ScaledNumber power_of_two(std::int64_t exponent) {
    ScaledNumber n;
    n.mantissa_ = 0.5;
    n.exponent_ = exponent + 1;
    return n;
  }
  // 2^log2_value (log2_value may be any finite double, also far beyond 1024).
  static ScaledNumber from_log2(double log2_value) {
    const double whole = std::floor(log2_value);
    ScaledNumber n;
    n.set(std::exp2(log2_value - whole), static_cast<std::int64_t>(whole));
    return n;
  }

  bool is_zero() const { return mantissa_ == 0; }
  double mantissa() const { return mantissa_; }   // in [0.5, 1), or 0
  std::int64_t exponent() const { return exponent_; }

  // log2 and log10 of the value; -inf for zero.
  double log2() const {
    if (is_zero()) return -std::numeric_limits<double>::infinity();
    return std::log2(mantissa_) + static_cast<double>(exponent_);
  }
  double log10() const {
    if (is_zero()) return -std::numeric_limits<double>::infinity();
    return std::log10(mantissa_) + static_cast<double>(exponent_) * 0.30102999566398119521;
  }
  // The value as a double: +inf beyond its range.
  double to_double() const { return std::ldexp(mantissa_, static_cast<int>(clamp_exponent(exponent_))); }

  ScaledNumber& operator*=(const ScaledNumber& other) {
    if (is_zero() || other.is_zero()) {
      *this = ScaledNumber();
      return *this;
    }
    set(mantissa_ * other.mantissa_, exponent_ + other.exponent_);
    return *this;
  }
  ScaledNumber& operator*=(double factor) {
    set(mantissa_ * factor, exponent_);
    return *this;
  }
  ScaledNumber& operator+=(const ScaledNumber& other) {
    if (other.is_zero()) return *this;
    if (is_zero()) {
      *this = other;
      return *this;
    }
    // Align the smaller to the larger; past 64 binary orders it no longer changes a double.
    if (exponent_ >= other.exponent_) {
      const std::int64_t shift = exponent_ - other.exponent_;
      if (shift < 64) set(mantissa_ + std::ldexp(other.mantissa_, -static_cast<int>(shift)), exponent_);
    } else {
      const std::int64_t shift = other.exponent_ - exponent_;
      *this = shift < 64 ? from_parts(other.mantissa_ + std::ldexp(mantissa_, -static_cast<int>(shift)),
                                      other.exponent_)
                         : other;
    }
    return *this;
  }
  friend ScaledNumber operator*(ScaledNumber a, const ScaledNumber& b) { return a *= b; }
  friend ScaledNumber operator+(ScaledNumber a, const ScaledNumber& b) { return a += b; }

  friend bool operator<(const ScaledNumber& a, const ScaledNumber& b) {
    if (a.is_zero() || b.is_zero()) return a.is_zero() && !b.is_zero();
    if (a.exponent_ != b.exponent_) return a.exponent_ < b.exponent_;
    return a.mantissa_ < b.mantissa_;
  }
  friend bool operator>(const ScaledNumber& a, const ScaledNumber& b) { return b < a; }
  friend bool operator<=(const ScaledNumber& a, const ScaledNumber& b) { return !(b < a); }
  friend bool operator>=(const ScaledNumber& a, const ScaledNumber& b) { return !(a < b); }
  friend bool operator==(const ScaledNumber& a, const ScaledNumber& b) {
    return a.mantissa_ == b.mantissa_ && a.exponent_ == b.exponent_;
  }

 private:
  static std::int64_t clamp_exponent(std::int64_t e) { return e < -2000 ? -2000 : (e > 2000 ? 2000 : e); }
  static ScaledNumber from_parts(double m, std::int64_t e) {
    ScaledNumber n;
    n.set(m, e);
    return n;
  }
  // value = m * 2^e, renormalized so that the mantissa lies in [0.5, 1).
  void set(double m, std::int64_t e) {
    if (m == 0) {
      mantissa_ = 0;
      exponent_ = 0;
      return;
    }
    int shift = 0;
    mantissa_ = std::frexp(m, &shift);
    exponent_ = e + shift;
  }

  double mantissa_ = 0;
  std::int64_t exponent_ = 0;
};

}  // namespace kspin::tnco
