#include "volume.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cstdio>

namespace sinter {

Gyration gyration(const Points &p) {
  Gyration g;
  if (p.n == 0)
    return g;
  double *c = g.centre;
  for (std::size_t i = 0; i < p.n; ++i) {
    c[0] += p.x[i];
    c[1] += p.y[i];
    c[2] += p.z[i];
  }
  const double n = static_cast<double>(p.n);
  for (int d = 0; d < 3; ++d)
    c[d] /= n;
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double dx = p.x[i] - c[0], dy = p.y[i] - c[1], dz = p.z[i] - c[2];
    xx += dx * dx;
    xy += dx * dy;
    xz += dx * dz;
    yy += dy * dy;
    yz += dy * dz;
    zz += dz * dz;
  }
  xx /= n, xy /= n, xz /= n, yy /= n, yz /= n, zz /= n;
  g.determinant = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
  return g;
}

double hull_volume(const Points &p) {
  if (p.n < 4)
    return 0;
  std::vector<coordT> coordinates(3 * p.n);
  for (std::size_t i = 0; i < p.n; ++i) {
    coordinates[3 * i] = p.x[i];
    coordinates[3 * i + 1] = p.y[i];
    coordinates[3 * i + 2] = p.z[i];
  }
  qhT state;
  qhT *qh = &state;
  // qhull reports degenerate input (e.g. coplanar centres) on its error stream: discard the text, the
  // exit code says enough.
  FILE *sink = std::fopen("/dev/null", "w");
  qh_zero(qh, sink);
  char command[] = "qhull Qt";
  double volume = 0;
  if (qh_new_qhull(qh, 3, static_cast<int>(p.n), coordinates.data(), False, command, nullptr, sink) == 0) {
    qh_getarea(qh, qh->facet_list);
    volume = qh->totvol;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (sink != nullptr)
    std::fclose(sink);
  return volume;
}

} // namespace sinter
