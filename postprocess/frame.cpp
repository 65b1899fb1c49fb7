#include "frame.h"

#include <cmath>

namespace sinter {

std::string step_at(const Frame &frame, std::size_t line) {
  return frame.source + (line > 0 ? ":" + std::to_string(line) : "") + ": step " + std::to_string(frame.step);
}

double Box::width(int d) const {
  const double lx = length(0), ly = length(1), lz = length(2);
  // width = V / |area of the face spanned by the two other edge vectors|
  switch (d) {
  case 0: // b x c = (ly*lz, -xy*lz, xy*yz - ly*xz)
    return volume() /
           std::sqrt(ly * lz * ly * lz + xy * lz * xy * lz + (xy * yz - ly * xz) * (xy * yz - ly * xz));
  case 1: // c x a = (0, lz*lx, -yz*lx)
    return volume() / (lx * std::sqrt(yz * yz + lz * lz));
  default:
    return lz;
  }
}

void Box::minimum_image(double &dx, double &dy, double &dz) const {
  // Fractional coordinates s = H^-1 d with H upper triangular, rounded along periodic directions.
  const double lx = length(0), ly = length(1), lz = length(2);
  double sz = dz / lz;
  double sy = (dy - yz * sz) / ly;
  double sx = (dx - xy * sy - xz * sz) / lx;
  if (periodic[2])
    sz -= std::nearbyint(sz);
  if (periodic[1])
    sy -= std::nearbyint(sy);
  if (periodic[0])
    sx -= std::nearbyint(sx);
  dx = lx * sx + xy * sy + xz * sz;
  dy = ly * sy + yz * sz;
  dz = lz * sz;
}

void Frame::resize(std::size_t n) {
  id.resize(n);
  x.resize(n);
  y.resize(n);
  z.resize(n);
  radius.resize(n);
  if (!type.empty())
    type.resize(n);
}

} // namespace sinter
