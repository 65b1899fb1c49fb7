// Per-frame `.vtp` files with the per-particle measures, plus a `.pvd` collection for ParaView.
#pragma once

#include "analysis.h"

#include <string>
#include <vector>

namespace sinter {

class VtkSeriesWriter {
public:
  // Creates `directory` if needed.
  explicit VtkSeriesWriter(std::string directory);
  // Writes DIRECTORY/sinter_STEP.vtp; `time` goes into the collection (the step when there is no --dt).
  void write(std::int64_t step, double time, const ParticleFields &fields);
  // Writes DIRECTORY/sinter.pvd listing the frames written so far.
  void finish() const;

private:
  std::string directory_;
  std::vector<std::pair<double, std::string>> written_; // time, file name
};

} // namespace sinter
