#include "line_reader.h"

#include "frame.h"
#include "uninitialised.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <thread>

namespace sinter {

namespace {

constexpr std::size_t kChunk = std::size_t{1} << 22;

bool starts_gzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

// The open file `fd` (which it closes) read through a buffer: its bytes as they are, or, when it starts
// with the gzip magic bytes, the text of its gzip members one after the other (as `cat a.gz b.gz` joins
// them). Bytes after the last member that start no member are an error, not passed over as zlib's gzread
// does: they may be text appended to the file.
class StreamSource final : public ByteSource {
public:
  explicit StreamSource(int fd) : fd_(fd), input_(std::size_t{1} << 20) { stream_.next_in = input_.data(); }
  ~StreamSource() override {
    if (mode_ == Mode::gzip)
      inflateEnd(&stream_);
    ::close(fd_);
  }
  StreamSource(const StreamSource &) = delete;
  StreamSource &operator=(const StreamSource &) = delete;

  std::size_t read(char *buffer, std::size_t size) override {
    if (mode_ == Mode::unknown)
      start();
    if (mode_ == Mode::plain)
      return read_plain(buffer, size);
    for (;;) {
      if (member_ended_ && !next_member())
        return 0;
      if (stream_.avail_in == 0)
        refill();
      stream_.next_out = reinterpret_cast<Bytef *>(buffer);
      stream_.avail_out = static_cast<uInt>(std::min<std::size_t>(size, UINT_MAX));
      const int code = inflate(&stream_, Z_NO_FLUSH);
      const std::size_t produced = std::min<std::size_t>(size, UINT_MAX) - stream_.avail_out;
      if (code == Z_STREAM_END)
        member_ended_ = true;
      else if (code == Z_DATA_ERROR || code == Z_NEED_DICT) // this read's text is dropped with it
        throw ReadError(stream_.msg != nullptr ? stream_.msg : "invalid gzip data", false);
      else if (code == Z_MEM_ERROR)
        throw ReadError("out of memory");
      else if (produced == 0 && stream_.avail_in == 0 && at_end_)
        throw ReadError("unexpected end of file"); // a member cut short
      if (produced > 0)
        return produced;
    }
  }

private:
  enum class Mode { unknown, plain, gzip };

  // Reads until two bytes are buffered (or the file ends) and picks the mode from them.
  void start() {
    while (stream_.avail_in < 2 && !at_end_)
      refill();
    if (!starts_gzip(pending())) {
      mode_ = Mode::plain;
      return;
    }
    if (inflateInit2(&stream_, 16 + MAX_WBITS) != Z_OK) // gzip members only
      throw ReadError("out of memory");
    // (inflateInit2 leaves the buffered input alone.)
    mode_ = Mode::gzip;
  }

  std::string_view pending() const {
    return std::string_view(reinterpret_cast<const char *>(stream_.next_in), stream_.avail_in);
  }

  // Moves the unread input to the front of the buffer and reads more behind it.
  void refill() {
    std::memmove(input_.data(), stream_.next_in, stream_.avail_in);
    stream_.next_in = reinterpret_cast<Bytef *>(input_.data());
    ssize_t n = 0;
    do
      n = ::read(fd_, input_.data() + stream_.avail_in, input_.size() - stream_.avail_in);
    while (n < 0 && errno == EINTR);
    if (n < 0)
      throw ReadError(std::strerror(errno));
    at_end_ = n == 0;
    offset_ += static_cast<std::size_t>(n);
    stream_.avail_in += static_cast<uInt>(n);
  }

  std::size_t read_plain(char *buffer, std::size_t size) {
    if (stream_.avail_in == 0 && !at_end_)
      refill();
    const std::size_t n = std::min<std::size_t>(size, stream_.avail_in);
    std::memcpy(buffer, stream_.next_in, n);
    stream_.next_in += n;
    stream_.avail_in -= static_cast<uInt>(n);
    return n;
  }

  // After a member: false at the end of the file; true, with the inflater reset, when another member
  // follows; ReadError for anything else.
  bool next_member() {
    while (stream_.avail_in < 2 && !at_end_)
      refill();
    if (stream_.avail_in == 0)
      return false;
    if (!starts_gzip(pending()))
      throw ReadError("the gzip data end at byte " + std::to_string(offset_ - stream_.avail_in) +
                      " of the file, and the bytes after them are not gzip data (text appended to a "
                      "compressed file?)");
    inflateReset(&stream_);
    member_ended_ = false;
    return true;
  }

  int fd_;
  std::vector<unsigned char> input_;
  z_stream stream_{};
  Mode mode_ = Mode::unknown;
  bool at_end_ = false;       // the file has no more bytes to read
  bool member_ended_ = false; // the inflater reached the end of a member
  std::size_t offset_ = 0;    // bytes read from the file
};

// A plain regular file, mapped into memory.
class MappedFileSource final : public ByteSource {
public:
  MappedFileSource(void *map, std::size_t size) : map_(map), size_(size) {}
  ~MappedFileSource() override {
    if (size_ > 0)
      munmap(map_, size_);
  }
  MappedFileSource(const MappedFileSource &) = delete;
  MappedFileSource &operator=(const MappedFileSource &) = delete;

  std::size_t read(char *, std::size_t) override { return 0; }
  std::optional<std::string_view> contents() const override {
    return std::string_view(static_cast<const char *>(map_), size_);
  }

private:
  void *map_;
  std::size_t size_;
};

// The storage of the last text inflated whole, kept for the next one: a series of one gzip file per frame
// then writes into pages it has touched already instead of faulting in fresh ones (~40 ms per 129 MB).
struct SpareText {
  std::mutex mutex;
  UninitialisedVector<char> text;
};
SpareText &spare_text() {
  static SpareText spare;
  return spare;
}

// Storage for `size` bytes: the spare text's when it is large enough.
UninitialisedVector<char> text_storage(std::size_t size) {
  SpareText &spare = spare_text();
  UninitialisedVector<char> text;
  {
    const std::lock_guard<std::mutex> lock(spare.mutex);
    if (spare.text.capacity() >= size)
      text = std::move(spare.text);
    spare.text = {};
  }
  // Room for a few per cent more, so that the next frame's file, a little longer, fits too (pages
  // never written are never touched).
  if (text.capacity() < size)
    text.reserve(size + size / 16);
  text.resize(size);
  return text;
}

// A gzip file inflated whole into memory.
class InflatedSource final : public ByteSource {
public:
  explicit InflatedSource(UninitialisedVector<char> text) : text_(std::move(text)) {}
  ~InflatedSource() override {
    SpareText &spare = spare_text();
    const std::lock_guard<std::mutex> lock(spare.mutex);
    spare.text = std::move(text_);
  }
  InflatedSource(const InflatedSource &) = delete;
  InflatedSource &operator=(const InflatedSource &) = delete;
  std::size_t read(char *, std::size_t) override { return 0; }
  std::optional<std::string_view> contents() const override {
    return std::string_view(text_.data(), text_.size());
  }

private:
  UninitialisedVector<char> text_;
};

// Maps the pages of [data, data + size) that are not mapped yet, without writing any byte of them
// (MADV_POPULATE_WRITE, Linux 5.14; nothing happens on older kernels), 16 MB at a time until `stop`.
void fault_in(char *data, std::size_t size, const std::atomic<bool> &stop) {
#if defined(MADV_POPULATE_WRITE)
  constexpr std::uintptr_t kStep = std::uintptr_t{1} << 24;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto first = (reinterpret_cast<std::uintptr_t>(data) + page - 1) / page * page;
  const auto last = (reinterpret_cast<std::uintptr_t>(data) + size) / page * page;
  for (std::uintptr_t from = first; from < last && !stop.load(std::memory_order_relaxed); from += kStep)
    madvise(reinterpret_cast<void *>(from), std::min(kStep, last - from), MADV_POPULATE_WRITE);
#else
  (void)data;
  (void)size;
  (void)stop;
#endif
}

// Largest text inflated whole; larger files are streamed through zlib.
constexpr std::size_t kMaxInflated = std::size_t{1} << 31;
// Deflate expands its input at most 1032 times (zlib's FAQ): a size field beyond that is damaged, and
// the text is not allocated for it.
constexpr std::size_t kMaxExpansion = 1032;

// The text of the gzip file `path` (mapped: `compressed`), inflated at once by libdeflate (twice as fast
// as zlib's stream on this machine), when it is one gzip member whose size field (its last 4 bytes, the
// text's size mod 2^32) is at most kMaxInflated and gives the whole text. Null otherwise (several
// members, a larger text, a truncated or corrupt stream): zlib's stream reads those, and names the line
// where a stream breaks off.
std::unique_ptr<ByteSource> inflate_whole(std::string_view compressed) {
  if (compressed.size() < 18) // gzip header and trailer
    return nullptr;
  std::uint32_t size = 0;
  std::memcpy(&size, compressed.data() + compressed.size() - 4, 4); // little-endian
  if (size == 0 || size > kMaxInflated || size / kMaxExpansion > compressed.size())
    return nullptr;
  libdeflate_decompressor *inflater = libdeflate_alloc_decompressor();
  if (inflater == nullptr)
    return nullptr;
  UninitialisedVector<char> text = text_storage(size);
  // Another thread maps the text's fresh pages ahead of the inflater, which would otherwise stop at each
  // (40 ms of the 0.14 s of a fresh 129 MB text); it never writes into them, so the two may meet. It
  // stops with the inflater, which ends early when the size field is wrong.
  std::atomic<bool> inflated{false};
  std::thread fault([&] { fault_in(text.data(), text.size(), inflated); });
  std::size_t used = 0, written = 0;
  const libdeflate_result result = libdeflate_gzip_decompress_ex(
      inflater, compressed.data(), compressed.size(), text.data(), text.size(), &used, &written);
  inflated = true;
  fault.join();
  libdeflate_free_decompressor(inflater);
  if (result != LIBDEFLATE_SUCCESS || used != compressed.size() || written != text.size())
    return nullptr;
  return std::make_unique<InflatedSource>(std::move(text));
}

// The mapping of the open file `fd` if it is a regular file that can be mapped and does not start with
// the gzip magic bytes; for a gzip file, its text inflated whole when inflate_whole can; null otherwise.
// `fd` stays open.
std::unique_ptr<ByteSource> map_plain_file(int fd) {
  std::unique_ptr<ByteSource> source;
  struct stat status {};
  if (fstat(fd, &status) == 0 && S_ISREG(status.st_mode)) {
    const auto size = static_cast<std::size_t>(status.st_size);
    void *map = size > 0 ? mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0) : nullptr;
    if (map != MAP_FAILED) {
      auto mapped = std::make_unique<MappedFileSource>(map, size);
      const std::string_view bytes = *mapped->contents();
      source = starts_gzip(bytes) ? inflate_whole(bytes) : std::move(mapped);
    }
  }
  return source;
}

class MemorySource final : public ByteSource {
public:
  MemorySource(std::string_view bytes, bool streamed) : bytes_(bytes), streamed_(streamed) {}
  std::size_t read(char *buffer, std::size_t size) override {
    const std::size_t n = std::min(size, bytes_.size());
    std::memcpy(buffer, bytes_.data(), n);
    bytes_.remove_prefix(n);
    return n;
  }
  std::optional<std::string_view> contents() const override {
    return streamed_ ? std::nullopt : std::optional(bytes_);
  }

private:
  std::string_view bytes_;
  bool streamed_;
};

} // namespace

std::unique_ptr<ByteSource> open_file(const std::string &path) {
  // Opened once: a FIFO opened a second time would have lost what its writer wrote in between (or wait
  // for a writer that has gone).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw InputError(path + ": cannot open: " + std::strerror(errno));
  if (auto mapped = map_plain_file(fd)) {
    ::close(fd);
    return mapped;
  }
  return std::make_unique<StreamSource>(fd);
}

std::unique_ptr<ByteSource> memory_source(std::string_view bytes, bool streamed) {
  return std::make_unique<MemorySource>(bytes, streamed);
}

LineReader::LineReader(std::unique_ptr<ByteSource> source, std::string name)
    : source_(std::move(source)), name_(std::move(name)) {
  if (const auto bytes = source_->contents()) {
    data_ = bytes->data();
    end_ = bytes->size();
    eof_ = true;
  } else {
    buffer_.resize(kChunk);
    data_ = buffer_.data();
  }
}

bool LineReader::fill() {
  if (eof_)
    return false;
  // Keep the unread tail, make room behind it (growing the buffer for very long lines), read on.
  std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
  end_ -= begin_;
  begin_ = 0;
  if (buffer_.size() - end_ < kChunk / 2)
    buffer_.resize(buffer_.size() * 2);
  data_ = buffer_.data();
  std::size_t n = 0;
  try {
    n = source_->read(buffer_.data() + end_, buffer_.size() - end_);
  } catch (const ReadError &e) {
    // fill() reads on only when the unread tail holds no '\n': the input broke off in the line after
    // the last one returned, whose text so far is the tail. Corrupt data may lie anywhere in what zlib
    // dropped: the text is lost from that line on.
    fail_at(line_number_ + 1,
            e.in_text ? std::string("read error: ") + e.what()
                      : std::string("corrupt compressed data (") + e.what() +
                            "): the text is lost from this line on",
            std::string_view(data_ + begin_, end_ - begin_));
  }
  eof_ = n == 0;
  end_ += n;
  return n > 0;
}

bool LineReader::next(std::string_view &line) {
  std::size_t scanned = begin_;
  const char *newline = nullptr;
  // (No search of nothing: data_ is null for an empty file, which memchr must not be given.)
  while ((newline = scanned < end_
                        ? static_cast<const char *>(std::memchr(data_ + scanned, '\n', end_ - scanned))
                        : nullptr) == nullptr) {
    scanned = end_ - begin_; // relative to the tail that fill() moves to the front
    if (!fill()) {
      end_of_input();
      return false;
    }
  }
  line = take_line(newline);
  return true;
}

void LineReader::end_of_input() {
  const std::string_view tail(data_ + begin_, end_ - begin_);
  const std::size_t text = tail.find_first_not_of(" \t\r");
  if (text == std::string_view::npos) {
    begin_ = end_;
    return;
  }
  // Lines ending in '\r' alone (old Mac text) are one line, without a '\n'.
  const std::size_t carriage_return = tail.find('\r', text);
  if (carriage_return != std::string_view::npos &&
      tail.find_first_not_of(" \t\r", carriage_return) != std::string_view::npos)
    fail_at(line_number_ + 1, kCarriageReturnInside, tail);
  fail_at(line_number_ + 1,
          "the file ends inside this line, which has no newline: cut short (if the file is complete, end it "
          "with a newline)",
          tail);
}

std::string_view LineReader::take_line(const char *end) {
  const char *first = data_ + begin_;
  std::size_t length = static_cast<std::size_t>(end - first);
  line_begin_ = begin_;
  begin_ += length + 1;
  if (length > 0 && first[length - 1] == '\r')
    --length;
  ++line_number_;
  return std::string_view(first, length);
}

std::string_view LineReader::buffered_lines() {
  const void *newline = nullptr;
  while ((newline = begin_ < end_ ? ::memrchr(data_ + begin_, '\n', end_ - begin_) : nullptr) == nullptr)
    if (!fill()) {
      end_of_input();
      return {};
    }
  return std::string_view(
      data_ + begin_, static_cast<std::size_t>(static_cast<const char *>(newline) + 1 - (data_ + begin_)));
}

void LineReader::skip(std::size_t bytes, std::size_t lines) {
  begin_ += bytes;
  line_number_ += lines;
}

void LineReader::unread() {
  begin_ = line_begin_;
  --line_number_;
}

void LineReader::fail(std::string_view what, std::string_view text) const {
  fail_at(line_number_, what, text);
}

void LineReader::fail_at(std::size_t line, std::string_view what, std::string_view text) const {
  throw InputError(name_ + ":" + std::to_string(line) + ": " + printable(what, what.size()) + ": '" +
                   printable(text) + "'");
}

std::string printable(std::string_view text, std::size_t most) {
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  std::string shown;
  for (std::size_t k = 0; k < std::min(text.size(), most); ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (text.substr(k, kByteOrderMark.size()) == kByteOrderMark) {
      shown += "\\ufeff";
      k += kByteOrderMark.size() - 1;
    } else if (c == '\r') {
      shown += "\\r";
    } else if (c == '\0') {
      shown += "\\0";
    } else if ((c < 0x20 && c != '\t') || c == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      shown += "\\x";
      shown += kHex[c >> 4];
      shown += kHex[c & 15];
    } else {
      shown += static_cast<char>(c);
    }
  }
  if (text.size() > most)
    shown += "...";
  return shown;
}

} // namespace sinter
