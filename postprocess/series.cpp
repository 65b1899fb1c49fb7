#include "series.h"

#include "dump_vtk.h"

namespace sinter {

FrameSeries::FrameSeries(std::vector<std::string> paths, unsigned threads)
    : paths_(std::move(paths)), threads_(threads) {}

bool FrameSeries::next(Frame &frame) {
  while (file_ < paths_.size()) {
    const std::string &path = paths_[file_];
    if (is_vtk_file(path)) {
      read_vtk_frame(path, frame);
      ++file_;
      return in_order(frame);
    }
    if (!text_) {
      text_.emplace(path, threads_);
      text_->read_types(read_types_);
    }
    if (text_->next(frame))
      return in_order(frame);
    text_.reset();
    ++file_;
  }
  return false;
}

void FrameSeries::read_types(bool read) {
  read_types_ = read;
  if (text_)
    text_->read_types(read);
}

bool FrameSeries::in_order(const Frame &frame) {
  if (last_step_ && frame.step < *last_step_)
    throw InputError(frame.source + ": step " + std::to_string(frame.step) + " comes after step " +
                     std::to_string(*last_step_) + "; give the dumps in step order");
  last_step_ = frame.step;
  return true;
}

} // namespace sinter
