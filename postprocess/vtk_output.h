// Per-frame `.vtp` files with the per-particle measures, plus a `.pvd` collection for ParaView.
#pragma once

#include "analysis.h"

#include <future>
#include <string>
#include <vector>

namespace sinter {

// The files are compressed and written on a thread of their own, one at a time, while the caller goes on
// (with the next frame): write() returns once it has copied the fields. The caller must not use VTK (read
// VTK files) while a file is written, but after wait().
// Whether `name` is one that VtkSeriesWriter writes: sinter.pvd or sinter_STEP.vtp.
bool vtk_output_name(const std::string &name);

class VtkSeriesWriter {
public:
  // Creates `directory` if needed.
  explicit VtkSeriesWriter(std::string directory);
  VtkSeriesWriter(const VtkSeriesWriter &) = delete;
  VtkSeriesWriter &operator=(const VtkSeriesWriter &) = delete;
  // Waits for a file still being written.
  ~VtkSeriesWriter();
  // Starts writing DIRECTORY/sinter_STEP.vtp, after the file before it is written (an error of that one
  // comes here); `time` goes into the collection (the step when there is no --dt).
  void write(std::int64_t step, double time, const ParticleFields &fields);
  // Waits for the file being written; its error comes here.
  void wait();
  // Waits for the last file (its error comes here), then writes DIRECTORY/sinter.pvd listing the frames.
  // Returns the names of the sinter_STEP.vtp files in the directory that this run did not write (of an
  // earlier run), which ParaView's grouping of sinter_*.vtp would take for frames of this one.
  std::vector<std::string> finish();

private:
  std::string directory_;
  std::vector<std::pair<double, std::string>> written_; // time, file name
  std::future<void> writing_;                           // the file being written
};

} // namespace sinter
