// The frames of a series of dump files, in order, whatever their format.
#pragma once

#include "dump_text.h"
#include "line_reader.h"

#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sinter {

class FrameSeries {
public:
  // `threads`: threads for parsing text dumps; with more than one, the next text file is also opened (a
  // gzip file inflated) on a thread of its own while one is read. Throws InputError when a path does not
  // exist or is a directory.
  explicit FrameSeries(std::vector<std::string> paths, unsigned threads = 1);

  // Reads the next frame; false after the last. A frame with the step of the one before it (the last
  // frame of a run and the first of the next, dumped by two dump commands) is skipped and counted.
  // Throws InputError when the steps go backwards, and "FILE: no frames" for a text file without any.
  bool next(Frame &frame);
  // The frames skipped so far for repeating the step before them, and the first of them ("FILE:LINE:
  // step S", no line for a VTK file; empty when none).
  std::size_t repeated_steps() const { return repeated_steps_; }
  const std::string &first_repeated() const { return first_repeated_; }
  // Whether the frames read from now on take the type column of text dumps (the default); see
  // TextDumpReader::read_types. VTK files always give their types.
  void read_types(bool read);

private:
  // Reads the next frame of the files, whatever its step.
  bool read(Frame &frame);
  // Whether the frame goes on the series (false: it repeats the last step).
  bool in_order(const Frame &frame);
  // Starts opening file `file` in the background when it is a text file and there are threads for it.
  void open_ahead(std::size_t file);

  std::vector<std::string> paths_;
  std::size_t file_ = 0;
  std::optional<TextDumpReader> text_;             // open text file, if any
  std::future<std::unique_ptr<ByteSource>> ahead_; // file ahead_file_, opened in the background
  std::size_t ahead_file_ = 0;
  std::optional<std::int64_t> last_step_;
  unsigned threads_;
  bool read_types_ = true;
  bool last_empty_ = false;    // the last frame kept had no particles
  bool frame_in_file_ = false; // the open text file has given a frame
  std::size_t repeated_steps_ = 0;
  std::string first_repeated_;
};

} // namespace sinter
