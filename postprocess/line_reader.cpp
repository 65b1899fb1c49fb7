#include "line_reader.h"

#include "frame.h"

#include <zlib.h>

#include <cerrno>
#include <climits>
#include <cstring>

namespace sinter {

namespace {

constexpr std::size_t kChunk = std::size_t{1} << 22;
constexpr std::size_t kMaxShownText = 120;

class GzFileSource final : public ByteSource {
public:
  explicit GzFileSource(const std::string &path) : path_(path), file_(gzopen(path.c_str(), "rb")) {
    if (file_ == nullptr)
      throw InputError(path + ": cannot open: " + std::strerror(errno));
    gzbuffer(file_, 1 << 20);
  }
  ~GzFileSource() override { gzclose(file_); }
  GzFileSource(const GzFileSource &) = delete;
  GzFileSource &operator=(const GzFileSource &) = delete;

  std::size_t read(char *buffer, std::size_t size) override {
    const int n = gzread(file_, buffer, static_cast<unsigned>(std::min<std::size_t>(size, INT_MAX)));
    int code = Z_OK;
    const char *message = gzerror(file_, &code);
    // A truncated gzip stream is a soft error for zlib (Z_BUF_ERROR, then reads of 0 bytes): catch it at
    // the end, before the reader takes the cut-off last line for a complete one.
    if (n < 0 || (n == 0 && code == Z_BUF_ERROR)) {
      std::string_view what = code == Z_ERRNO ? std::strerror(errno) : message;
      if (what.substr(0, path_.size() + 2) == path_ + ": ") // zlib's messages start with the path
        what.remove_prefix(path_.size() + 2);
      throw InputError(path_ + ": read error: " + std::string(what));
    }
    return static_cast<std::size_t>(n);
  }

private:
  std::string path_;
  gzFile file_;
};

class MemorySource final : public ByteSource {
public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  std::size_t read(char *buffer, std::size_t size) override {
    const std::size_t n = std::min(size, bytes_.size());
    std::memcpy(buffer, bytes_.data(), n);
    bytes_.remove_prefix(n);
    return n;
  }

private:
  std::string_view bytes_;
};

} // namespace

std::unique_ptr<ByteSource> open_file(const std::string &path) {
  return std::make_unique<GzFileSource>(path);
}

std::unique_ptr<ByteSource> memory_source(std::string_view bytes) {
  return std::make_unique<MemorySource>(bytes);
}

LineReader::LineReader(std::unique_ptr<ByteSource> source, std::string name)
    : source_(std::move(source)), name_(std::move(name)), buffer_(kChunk) {}

bool LineReader::fill() {
  if (eof_)
    return false;
  // Keep the unread tail, make room behind it (growing the buffer for very long lines), read on.
  std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
  end_ -= begin_;
  begin_ = 0;
  if (buffer_.size() - end_ < kChunk / 2)
    buffer_.resize(buffer_.size() * 2);
  const std::size_t n = source_->read(buffer_.data() + end_, buffer_.size() - end_);
  eof_ = n == 0;
  end_ += n;
  return n > 0;
}

bool LineReader::next(std::string_view &line) {
  if (unread_) {
    unread_ = false;
    line = line_;
    ++line_number_;
    return true;
  }
  std::size_t scanned = begin_;
  const char *newline = nullptr;
  while ((newline = static_cast<const char *>(std::memchr(buffer_.data() + scanned, '\n', end_ - scanned))) ==
         nullptr) {
    scanned = end_ - begin_; // relative to the tail that fill() moves to the front
    if (!fill()) {
      if (begin_ == end_)
        return false;
      newline = buffer_.data() + end_; // last line without a terminator
      break;
    }
  }
  line = take_line(newline);
  return true;
}

std::string_view LineReader::take_line(const char *end) {
  const char *first = buffer_.data() + begin_;
  std::size_t length = static_cast<std::size_t>(end - first);
  begin_ = std::min(end_, begin_ + length + 1);
  if (length > 0 && first[length - 1] == '\r')
    --length;
  line_ = std::string_view(first, length);
  ++line_number_;
  return line_;
}

std::size_t LineReader::next_lines(std::size_t max, std::vector<std::string_view> &lines) {
  lines.clear();
  std::string_view line;
  if (max == 0 || !next(line)) // next() refills the buffer when needed; later lines come from it as is
    return 0;
  lines.push_back(line);
  const char *newline = nullptr;
  while (lines.size() < max && (newline = static_cast<const char *>(
                                    std::memchr(buffer_.data() + begin_, '\n', end_ - begin_))) != nullptr)
    lines.push_back(take_line(newline));
  return lines.size();
}

void LineReader::unread() {
  unread_ = true;
  --line_number_;
}

void LineReader::fail(std::string_view what, std::string_view text) const {
  fail_at(line_number_, what, text);
}

void LineReader::fail_at(std::size_t line, std::string_view what, std::string_view text) const {
  std::string shown(text.substr(0, kMaxShownText));
  if (text.size() > kMaxShownText)
    shown += "...";
  throw InputError(name_ + ":" + std::to_string(line) + ": " + std::string(what) + ": '" + shown + "'");
}

} // namespace sinter
