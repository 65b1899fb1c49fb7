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
  // Whether the frames read from now on take the type column of text dumps (the default); see
  // TextDumpReader::read_types. VTK files always give their types.
  void read_types(bool read);

private:
  bool in_order(const Frame &frame);

  std::vector<std::string> paths_;
  std::size_t file_ = 0;
  std::optional<TextDumpReader> text_; // open text file, if any
  std::optional<std::int64_t> last_step_;
  unsigned threads_;
  bool read_types_ = true;
};

} // namespace sinter
