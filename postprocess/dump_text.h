// Reader for LIGGGHTS/LAMMPS `dump custom` text files (plain or gzip), one or many frames per file.
#pragma once

#include "frame.h"
#include "line_reader.h"

namespace sinter {

// Columns are mapped by the names in the `ITEM: ATOMS` header: id; xu yu zu, or x y z (unwrapped with
// ix iy iz along periodic axes when present); radius or diameter; optional type. Other columns and unknown
// ITEM: sections are skipped. Any malformed or truncated input throws InputError naming file, line and text.
class TextDumpReader {
public:
  // `threads`: threads parsing the atom lines of big frames.
  TextDumpReader(std::unique_ptr<ByteSource> source, std::string name, unsigned threads = 1);
  explicit TextDumpReader(const std::string &path, unsigned threads = 1);

  // Reads the next frame into `frame` (reusing its storage); false at the end of the input.
  bool next(Frame &frame);
  // Whether the frames read from now on take the type column (the default); without it they have no
  // types, as if the column were not there, and its text is not checked.
  void read_types(bool read) { read_types_ = read; }

private:
  LineReader lines_;
  unsigned threads_;
  bool read_types_ = true;
  std::array<UninitialisedVector<int>, 3> image_; // image flags of the atoms being read (all filled)
  std::int64_t atoms_announced_ = -1;             // by the frame read last; -1 before the first
};

} // namespace sinter
