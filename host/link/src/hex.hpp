// Hexadecimal digits for the two text encodings of CAN frames: candump logs and slcan lines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pushgrasp::link::detail {

inline constexpr char kHexDigits[] = "0123456789ABCDEF";

/// Value of one hex digit (either case), or -1 when `c` is not one.
constexpr int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// Decodes the 2·n hex digits at the front of `hex` into out[0..n); false (out partly
/// written) if `hex` is shorter or holds a non-digit.
constexpr bool decodeHexBytes(std::string_view hex, std::uint8_t* out, std::size_t n) {
  if (hex.size() < 2 * n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const int hi = hexValue(hex[2 * i]);
    const int lo = hexValue(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return true;
}

}  // namespace pushgrasp::link::detail
