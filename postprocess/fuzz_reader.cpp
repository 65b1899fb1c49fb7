// libFuzzer entry point: the dump text reader and the analysis must reject any input cleanly
// (InputError) and never crash. Replayed over tests/postprocess/fuzz_corpus by ctest in every build.
#include "analysis.h"
#include "dump_text.h"

#include <cstddef>
#include <cstdint>
#include <optional>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  constexpr std::size_t kMaxAnalysed = 2000; // keeps pathological all-pairs inputs fast
  try {
    // Both ways of reading: all bytes in memory (like a mapped file) and through the buffer (like gzip).
    const bool streamed = size % 4 >= 2;
    sinter::TextDumpReader reader(
        sinter::memory_source(std::string_view(reinterpret_cast<const char *>(data), size), streamed),
        "fuzz");
    sinter::Frame frame;
    std::optional<sinter::Analysis> analysis;
    sinter::StepTimes times;
    sinter::ParticleFields fields;
    sinter::AnalysisOptions options;
    options.intersect = size % 2 == 0;
    // Types of the first frame only, as sinter-post reads them with --vtk, or none.
    reader.read_types(size % 8 >= 4);
    while (reader.next(frame)) {
      reader.read_types(false);
      if (frame.size() > kMaxAnalysed)
        continue;
      if (analysis) {
        analysis->analyse(frame, &fields, times);
      } else {
        analysis.emplace(frame, options);
        analysis->analyse_first(frame, &fields, times);
      }
    }
  } catch (const sinter::InputError &) {
  }
  return 0;
}
