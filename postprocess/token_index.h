// Where the fields and the lines of a block of dump text start and end, found 64 bytes at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sinter {

// The index of a block of text that starts at the start of a line. A field is a run of bytes other
// than ' ', '\t' and '\n'; its start is an offset whose byte is none of these and either opens the
// block or follows one of them.
struct TokenIndex {
  static constexpr std::size_t kMaxBlock = std::size_t{1} << 16; // bytes, so that offsets fit 32 bits

  std::vector<std::uint32_t> field_starts; // the first `fields` entries (the vector has room beyond)
  std::vector<std::uint32_t> line_ends;    // offsets of the '\n', the first `lines` entries
  std::size_t fields = 0, lines = 0;
  bool carriage_return = false; // a '\r' is in the block (it ends a line only right before '\n')
};

// How far ahead passes over dump text prefetch it (a hint: beyond the text it is harmless). The
// processor's prefetcher alone falls behind: the file was read at half the memory bandwidth.
inline constexpr std::size_t kPrefetchDistance = 2048;

// Indexes the `size` (at most TokenIndex::kMaxBlock) bytes at `text`: with AVX2 where the processor has
// it and SINTER_POST_SCALAR is not set (the tests run both), else index_tokens_portable.
void index_tokens(const char *text, std::size_t size, TokenIndex &index);
void index_tokens_portable(const char *text, std::size_t size, TokenIndex &index);

} // namespace sinter
