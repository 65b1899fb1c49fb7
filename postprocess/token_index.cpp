#include "token_index.h"

#include "byte_words.h"
#include "cpu.h"

#include <algorithm>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sinter {

namespace {

// One bit per byte of a 64-byte chunk, the first byte in the lowest bit.
struct ChunkMasks {
  std::uint64_t separator = 0; // ' ', '\t' or '\n'
  std::uint64_t newline = 0;
  std::uint64_t carriage_return = 0;
};

// The masks of the `size` (at most 64) bytes at `p`, 8 bytes at a time in words where it can; the bytes
// beyond count as separators, so that no field starts there.
ChunkMasks masks_portable(const char *p, std::size_t size) {
  ChunkMasks m;
  std::size_t k = 0;
  for (; size - k >= 8; k += 8) {
    const std::uint64_t w = load_word(p + k);
    const std::uint64_t newline = bytes_equal(w, '\n');
    std::uint64_t separator = bytes_equal(w, ' ') | newline, carriage_return = 0;
    if (bytes_below_33(w) != separator) { // a tab, '\r' or another control character: rare
      separator |= bytes_equal(w, '\t');
      carriage_return = bytes_equal(w, '\r');
    }
    m.separator |= flag_bits(separator) << k;
    m.newline |= flag_bits(newline) << k;
    m.carriage_return |= flag_bits(carriage_return) << k;
  }
  if (size < 64)
    m.separator |= ~std::uint64_t{0} << size;
  for (; k < size; ++k) {
    const char c = p[k];
    const std::uint64_t bit = std::uint64_t{1} << k;
    m.separator |= c == ' ' || c == '\t' || c == '\n' ? bit : 0;
    m.newline |= c == '\n' ? bit : 0;
    m.carriage_return |= c == '\r' ? bit : 0;
  }
  return m;
}

// The position of the lowest set bit; any value for 0 (defined, unlike __builtin_ctzll(0)).
int lowest_bit(std::uint64_t mask) { return __builtin_ctzll(mask | std::uint64_t{1} << 63); }

// Appends base + the positions of the set bits of `mask`, lowest first, to the `count` entries at `out`.
// Eight at a time without a branch per bit, so it writes up to 8 entries beyond the new count.
inline void append_bits(std::uint64_t mask, std::uint32_t base, std::uint32_t *out, std::size_t &count) {
  const auto bits = static_cast<std::size_t>(__builtin_popcountll(mask));
  std::uint32_t *p = out + count;
  count += bits;
  for (std::size_t written = 0;; written += 8, p += 8) {
    for (int k = 0; k < 8; ++k) {
      p[k] = base + static_cast<std::uint32_t>(lowest_bit(mask));
      mask &= mask - 1;
    }
    if (written + 8 >= bits)
      return;
  }
}

// Room for every field and line of `size` bytes and the 8 entries append_bits may write beyond them.
void prepare(std::size_t size, TokenIndex &index) {
  constexpr std::size_t kSlack = 8;
  if (index.field_starts.size() < size / 2 + 1 + kSlack)
    index.field_starts.resize(size / 2 + 1 + kSlack);
  if (index.line_ends.size() < size + kSlack)
    index.line_ends.resize(size + kSlack);
  index.fields = index.lines = 0;
  index.carriage_return = false;
}

// Adds the chunk at offset `base`; `previous_separator` (1 at the start of the block) carries whether the
// byte before the chunk was a separator.
inline void add_chunk(const ChunkMasks &m, std::uint32_t base, std::uint64_t &previous_separator,
                      TokenIndex &index) {
  const std::uint64_t starts = ~m.separator & (m.separator << 1 | previous_separator);
  previous_separator = m.separator >> 63;
  append_bits(starts, base, index.field_starts.data(), index.fields);
  if (m.newline != 0)
    append_bits(m.newline, base, index.line_ends.data(), index.lines);
  index.carriage_return = index.carriage_return || m.carriage_return != 0;
}

#if defined(__x86_64__)
[[gnu::target("avx2")]] inline std::uint64_t byte_mask(__m256i low, __m256i high) {
  return static_cast<std::uint32_t>(_mm256_movemask_epi8(low)) |
         std::uint64_t{static_cast<std::uint32_t>(_mm256_movemask_epi8(high))} << 32;
}

[[gnu::target("avx2,bmi,popcnt")]] void index_tokens_avx2(const char *text, std::size_t size,
                                                          TokenIndex &index) {
  prepare(size, index);
  const __m256i space = _mm256_set1_epi8(' '), tab = _mm256_set1_epi8('\t'), newline = _mm256_set1_epi8('\n'),
                carriage_return = _mm256_set1_epi8('\r');
  std::uint64_t previous_separator = 1;
  std::size_t offset = 0;
  for (; size - offset >= 64; offset += 64) {
    __builtin_prefetch(text + offset + kPrefetchDistance);
    const __m256i low = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(text + offset)),
                  high = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(text + offset + 32));
    const __m256i newline_low = _mm256_cmpeq_epi8(low, newline),
                  newline_high = _mm256_cmpeq_epi8(high, newline);
    ChunkMasks m;
    m.separator = byte_mask(
        _mm256_or_si256(_mm256_or_si256(_mm256_cmpeq_epi8(low, space), _mm256_cmpeq_epi8(low, tab)),
                        newline_low),
        _mm256_or_si256(_mm256_or_si256(_mm256_cmpeq_epi8(high, space), _mm256_cmpeq_epi8(high, tab)),
                        newline_high));
    m.newline = byte_mask(newline_low, newline_high);
    m.carriage_return =
        byte_mask(_mm256_cmpeq_epi8(low, carriage_return), _mm256_cmpeq_epi8(high, carriage_return));
    add_chunk(m, static_cast<std::uint32_t>(offset), previous_separator, index);
  }
  if (offset < size)
    add_chunk(masks_portable(text + offset, size - offset), static_cast<std::uint32_t>(offset),
              previous_separator, index);
}
#endif

using Indexer = void (*)(const char *, std::size_t, TokenIndex &);

Indexer best_indexer() {
#if defined(__x86_64__)
  if (avx2_enabled())
    return index_tokens_avx2;
#endif
  return index_tokens_portable;
}

} // namespace

void index_tokens_portable(const char *text, std::size_t size, TokenIndex &index) {
  prepare(size, index);
  std::uint64_t previous_separator = 1;
  for (std::size_t offset = 0; offset < size; offset += 64) {
    __builtin_prefetch(text + offset + kPrefetchDistance);
    add_chunk(masks_portable(text + offset, std::min<std::size_t>(64, size - offset)),
              static_cast<std::uint32_t>(offset), previous_separator, index);
  }
}

void index_tokens(const char *text, std::size_t size, TokenIndex &index) {
  static const Indexer indexer = best_indexer();
  indexer(text, size, index);
}

} // namespace sinter
