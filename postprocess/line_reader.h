// Line-by-line access to a (possibly gzip-compressed) file through one large buffer.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sinter {

// Where the bytes come from.
class ByteSource {
public:
  virtual ~ByteSource() = default;
  // Reads up to `size` bytes into `buffer`; returns 0 at the end. Throws InputError on read errors.
  virtual std::size_t read(char *buffer, std::size_t size) = 0;
};

// A file on disk, plain or gzip-compressed (zlib detects which).
std::unique_ptr<ByteSource> open_file(const std::string &path);
// Bytes in memory (the caller keeps them alive).
std::unique_ptr<ByteSource> memory_source(std::string_view bytes);

class LineReader {
public:
  LineReader(std::unique_ptr<ByteSource> source, std::string name);

  // The next line without its line terminator; false at the end of the input. The view stays valid
  // until the next call.
  bool next(std::string_view &line);
  // Up to `max` next lines into `lines`, as many as the buffer holds (at least one unless at the end of
  // the input); returns how many. The views stay valid until the next call of next() or next_lines();
  // the last one is line number line_number().
  std::size_t next_lines(std::size_t max, std::vector<std::string_view> &lines);
  // Makes the next call to next() return the current line again.
  void unread();
  // Number of the line last returned by next(), counting from 1.
  std::size_t line_number() const { return line_number_; }
  const std::string &name() const { return name_; }
  // Throws InputError "NAME:LINE: what: 'text'" for the current line, or for line number `line`.
  [[noreturn]] void fail(std::string_view what, std::string_view text) const;
  [[noreturn]] void fail_at(std::size_t line, std::string_view what, std::string_view text) const;

private:
  bool fill();
  std::string_view take_line(const char *end);

  std::unique_ptr<ByteSource> source_;
  std::string name_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0; // unread bytes are buffer_[begin_, end_)
  bool eof_ = false;
  bool unread_ = false;
  std::string_view line_;
  std::size_t line_number_ = 0;
};

} // namespace sinter
