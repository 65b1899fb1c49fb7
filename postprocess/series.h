// The frames of a series of dump files, in order, whatever their format.
#pragma once

#include "dump_text.h"

#include <optional>
#include <string>
#include <vector>

namespace sinter {

class FrameSeries {
public:
  // `threads`: threads for parsing text dumps.
  explicit FrameSeries(std::vector<std::string> paths, unsigned threads = 1);

  // Reads the next frame; false after the last. Throws InputError when the steps go backwards.
  bool next(Frame &frame);

private:
  bool in_order(const Frame &frame);

  std::vector<std::string> paths_;
  std::size_t file_ = 0;
  std::optional<TextDumpReader> text_; // open text file, if any
  std::optional<std::int64_t> last_step_;
  unsigned threads_;
};

} // namespace sinter
