// Line-by-line access to a (possibly gzip-compressed) file: a plain file is mapped into memory, other
// input is read through one large buffer.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sinter {

// `text` fit for a one-line message: its first `most` bytes (then "..."), control characters but tabs
// written as \r, \0 or \xNN and a UTF-8 byte-order mark as \ufeff (a NUL cut the message short, a
// carriage return garbled it on a terminal, a byte-order mark hid in it).
std::string printable(std::string_view text, std::size_t most = 120);

// What is wrong with a line holding a '\r' before more text (lines ending in '\r' alone, old Mac text).
inline constexpr const char *kCarriageReturnInside =
    "a carriage return inside the line: lines end in '\\n' or '\\r\\n'";

// A source that cannot be read on (a truncated gzip stream, an I/O error): `what` says why; the line
// reader adds the file name and the line where the input broke off (`in_text` false: corrupt compressed
// data, found only after the text it spoils, which is lost from that line on).
class ReadError : public std::runtime_error {
public:
  explicit ReadError(const std::string &what, bool in_text = true)
      : std::runtime_error(what), in_text(in_text) {}
  bool in_text;
};

// Where the bytes come from.
class ByteSource {
public:
  virtual ~ByteSource() = default;
  // Reads up to `size` bytes into `buffer`; returns 0 at the end. Throws ReadError on read errors.
  virtual std::size_t read(char *buffer, std::size_t size) = 0;
  // All of the bytes at once when the source holds them in memory (then read() is not called).
  virtual std::optional<std::string_view> contents() const { return std::nullopt; }
};

// A file on disk, plain or gzip-compressed. A plain regular file is mapped into memory; gzip files and
// anything that cannot be mapped (pipes) are read through zlib, which detects the compression.
std::unique_ptr<ByteSource> open_file(const std::string &path);
// Bytes in memory (the caller keeps them alive); `streamed`: handed out by read() only, like a pipe.
std::unique_ptr<ByteSource> memory_source(std::string_view bytes, bool streamed = false);

class LineReader {
public:
  LineReader(std::unique_ptr<ByteSource> source, std::string name);

  // The next line without its line terminator; false at the end of the input. The view stays valid
  // until the next call. Every line ends in '\n' (LIGGGHTS ends each): text after the last one but
  // blanks is a line cut short, an InputError.
  bool next(std::string_view &line);
  // The unread complete lines that the buffer holds (for a mapped file: all of them), with their '\n'
  // terminators; reads on first when it holds none; empty at the end of the input (and InputError
  // for a line cut short, as next()). The text stays valid until the next call of another member.
  std::string_view buffered_lines();
  // Marks the first `bytes` of buffered_lines(), `lines` whole lines, as read: the last of them is
  // line number line_number() then.
  void skip(std::size_t bytes, std::size_t lines);
  // Makes the next call to next() return the line it returned last again.
  void unread();
  // Number of the line last returned by next(), counting from 1.
  std::size_t line_number() const { return line_number_; }
  const std::string &name() const { return name_; }
  // Throws InputError "NAME:LINE: what: 'text'" for the current line, or for line number `line`.
  [[noreturn]] void fail(std::string_view what, std::string_view text) const;
  [[noreturn]] void fail_at(std::size_t line, std::string_view what, std::string_view text) const;

private:
  bool fill();
  // At the end of the input: drops a tail of blanks, fails for anything else (a line cut short).
  void end_of_input();
  std::string_view take_line(const char *end);

  std::unique_ptr<ByteSource> source_;
  std::string name_;
  std::vector<char> buffer_;        // empty when the source holds its contents in memory
  const char *data_ = nullptr;      // buffer_ or the contents
  std::size_t begin_ = 0, end_ = 0; // unread bytes are data_[begin_, end_)
  bool eof_ = false;
  std::size_t line_begin_ = 0; // offset of the line last returned by next()
  std::size_t line_number_ = 0;
};

} // namespace sinter
