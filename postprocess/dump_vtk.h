// Reader for LIGGGHTS `dump custom/vtk` files: legacy `.vtk` or XML `.vtp`/`.vtu` (one frame per file).
#pragma once

#include "frame.h"

#include <string>

namespace sinter {

// True for the file names read as VTK (by extension); everything else is read as dump text.
bool is_vtk_file(const std::string &path);

// Reads the frame of one VTK file: points, point arrays `id`, `radius` (or `diameter`) and optional
// `type`; the step is the last group of digits in the file name (LIGGGHTS puts it there for `*`). VTK
// files carry no periodicity, so the frame has no box. Throws InputError naming the file (and turns off
// VTK's own printing of warnings and errors).
void read_vtk_frame(const std::string &path, Frame &frame);

// A message of VTK's error or warning macros without their "ERROR: In FILE, line N" line and
// "vtkClass (0x...): " prefix, and without trailing blanks.
std::string vtk_message_text(std::string text);

} // namespace sinter
