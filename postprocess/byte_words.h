// Tests on the 8 bytes of a 64-bit word at once (the first byte of the text in the lowest byte).
#pragma once

#include <cstdint>
#include <cstring>

namespace sinter {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the first byte of a word is its lowest");

// The 8 bytes at `p` as a word.
inline std::uint64_t load_word(const char *p) {
  std::uint64_t w = 0;
  std::memcpy(&w, p, 8);
  return w;
}

// 0x80 in each byte of `w` that equals `c`, 0 in the others (exact: (x & 0x7f) + 0x7f never carries out
// of its byte).
inline std::uint64_t bytes_equal(std::uint64_t w, char c) {
  constexpr std::uint64_t kLow7 = 0x7f7f7f7f7f7f7f7f;
  const std::uint64_t x = w ^ (0x0101010101010101 * static_cast<unsigned char>(c));
  return ~(((x & kLow7) + kLow7) | x) & ~kLow7;
}

// 0x80 in each byte of `w` below 33 (at most ' '), 0 in the others (exact): below 0x80, (b | 0x80) - 33
// keeps the high bit exactly when b >= 33 and borrows from no other byte; bytes from 0x80 on have it set.
inline std::uint64_t bytes_below_33(std::uint64_t w) {
  constexpr std::uint64_t kHigh = 0x8080808080808080;
  return ~((((w | kHigh) - 0x2121212121212121) & kHigh) | w) & kHigh;
}

// The 0x80 flags of the 8 bytes of a word as 8 bits, the first byte lowest: the multiplication moves the
// flag of byte k to bit 56 + k, and nothing else reaches bits 56-63.
inline std::uint64_t flag_bits(std::uint64_t flags) { return ((flags >> 7) * 0x0102040810204080) >> 56; }

} // namespace sinter
