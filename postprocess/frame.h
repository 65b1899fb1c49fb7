// One frame of a particle dump, as plain arrays (no framework types).
#pragma once

#include "uninitialised.h"

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sinter {

// A malformed input: the message already reads "FILE:LINE: what is wrong: 'offending text'".
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The simulation box of a LAMMPS/LIGGGHTS dump. Edge vectors a = (lx,0,0), b = (xy,ly,0), c = (xz,yz,lz).
struct Box {
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
  double xy = 0, xz = 0, yz = 0;
  std::array<bool, 3> periodic{};

  double length(int d) const { return hi[d] - lo[d]; }
  double volume() const { return length(0) * length(1) * length(2); }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  bool all_periodic() const { return periodic[0] && periodic[1] && periodic[2]; }
  // Distance between opposite faces normal to direction d (equals length(d) for an orthogonal box).
  double width(int d) const;
  // Applies the minimum-image convention along the periodic directions to a separation vector.
  void minimum_image(double &dx, double &dy, double &dz) const;
};

// The lengths that are read: coordinates and box bounds of magnitude up to kLargestLength, radii and
// diameters (the values in the files) from kSmallestSize. The analysis squares lengths, and the
// determinant of the gyration tensor goes as the sixth power of the compact's size; beyond these it would
// overflow or underflow.
inline constexpr double kLargestLength = 1e50, kSmallestSize = 1e-50;
// What they accept, for the error messages.
inline constexpr const char *kLengthRange = "a number from -1e50 to 1e50";
inline constexpr const char *kSizeRange = "a number from 1e-50 to 1e50";
// Whether a coordinate, all three of a position, a radius or diameter are accepted (false for NaN).
inline bool length_in_range(double v) { return v >= -kLargestLength && v <= kLargestLength; }
inline bool position_in_range(double x, double y, double z) {
  return length_in_range(x) && length_in_range(y) && length_in_range(z);
}
inline bool size_in_range(double v) { return v >= kSmallestSize && v <= kLargestLength; }

struct Frame {
  std::string source;         // file the frame came from
  std::size_t first_line = 0; // line number of its first atom line in a text dump; 0 for VTK files
  std::size_t step_line = 0;  // and of its step
  std::int64_t step = 0;
  std::optional<Box> box;
  // The readers fill every entry: resize() leaves new ones uninitialised (the first frame's pages are
  // then first touched by the threads that parse into them, not zeroed on one thread before).
  UninitialisedVector<std::int64_t> id;
  UninitialisedVector<double> x, y, z; // unwrapped when `unwrapped` is true
  UninitialisedVector<double> radius;
  UninitialisedVector<int> type; // empty when the dump has no type column
  // False when the box is periodic but the dump has neither xu/yu/zu nor ix/iy/iz along some periodic
  // direction: displacements then use the minimum image.
  bool unwrapped = true;

  std::size_t size() const { return id.size(); }
  // n particles in every array; the types too, unless there are none.
  void resize(std::size_t n);
};

// Where a frame is, for messages: "FILE: step N", and "FILE:LINE: step N" for a line > 0.
std::string step_at(const Frame &frame, std::size_t line = 0);

} // namespace sinter
