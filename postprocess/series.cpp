#include "series.h"

#include "dump_vtk.h"

#include <filesystem>
#include <utility>

namespace sinter {

FrameSeries::FrameSeries(std::vector<std::string> paths, unsigned threads)
    : paths_(std::move(paths)), threads_(threads) {
  // Every file is there before the first is read: a misspelt name stops the run at once.
  for (const std::string &path : paths_) {
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (!std::filesystem::exists(status))
      throw InputError(path + ": cannot open: No such file or directory");
    if (std::filesystem::is_directory(status))
      throw InputError(path + ": is a directory, not a dump file");
  }
}

bool FrameSeries::next(Frame &frame) {
  while (read(frame))
    if (in_order(frame))
      return true;
  return false;
}

bool FrameSeries::read(Frame &frame) {
  while (file_ < paths_.size()) {
    const std::string &path = paths_[file_];
    if (is_vtk_file(path)) {
      read_vtk_frame(path, frame);
      ++file_;
      return true;
    }
    if (!text_) {
      std::unique_ptr<ByteSource> source =
          ahead_.valid() && ahead_file_ == file_ ? ahead_.get() : open_file(path);
      text_.emplace(std::move(source), path, threads_);
      text_->read_types(read_types_);
      open_ahead(file_ + 1);
    }
    if (text_->next(frame)) {
      frame_in_file_ = true;
      return true;
    }
    // An empty file in a series (a dump cut off before its first frame, a wrong name in a glob) would
    // otherwise go unnoticed.
    if (!std::exchange(frame_in_file_, false))
      throw InputError(path + ": no frames");
    text_.reset();
    ++file_;
  }
  return false;
}

void FrameSeries::open_ahead(std::size_t file) {
  // A series of gzip files, one per frame: the next one is inflated while this one is parsed and
  // analysed (its errors come when it is read, as without).
  if (threads_ < 2 || file >= paths_.size() || is_vtk_file(paths_[file]))
    return;
  ahead_file_ = file;
  ahead_ = std::async(std::launch::async, [path = paths_[file]] { return open_file(path); });
}

void FrameSeries::read_types(bool read) {
  read_types_ = read;
  if (text_)
    text_->read_types(read);
}

bool FrameSeries::in_order(const Frame &frame) {
  if (last_step_ && frame.step < *last_step_)
    throw InputError(step_at(frame, frame.step_line) + " comes after step " + std::to_string(*last_step_) +
                     "; give the dumps in step order");
  // A frame with particles after an empty one of the same step (dumped before the insertion) is kept.
  if (last_step_ && frame.step == *last_step_ && !last_empty_) {
    if (repeated_steps_++ == 0)
      first_repeated_ = step_at(frame, frame.step_line);
    return false;
  }
  last_step_ = frame.step;
  last_empty_ = frame.size() == 0;
  return true;
}

} // namespace sinter
