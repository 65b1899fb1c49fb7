#include "volume.h"

#include "parallel.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cstdio>

namespace sinter {

namespace {

// Sums of up to six values, for chunked_sum.
struct Sums {
  double value[6] = {0, 0, 0, 0, 0, 0};
  Sums &operator+=(const Sums &other) {
    for (int k = 0; k < 6; ++k)
      value[k] += other.value[k];
    return *this;
  }
};

} // namespace

Gyration gyration(const Points &p, unsigned threads) {
  Gyration g;
  if (p.n == 0)
    return g;
  const double n = static_cast<double>(p.n);
  const Sums sums = chunked_sum<Sums>(p.n, threads, [&](std::size_t begin, std::size_t end) {
    double x = 0, y = 0, z = 0;
    for (std::size_t i = begin; i < end; ++i) {
      x += p.x[i];
      y += p.y[i];
      z += p.z[i];
    }
    return Sums{{x, y, z}};
  });
  double *c = g.centre;
  for (int d = 0; d < 3; ++d)
    c[d] = sums.value[d] / n;
  const Sums second = chunked_sum<Sums>(p.n, threads, [&](std::size_t begin, std::size_t end) {
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const double dx = p.x[i] - c[0], dy = p.y[i] - c[1], dz = p.z[i] - c[2];
      xx += dx * dx;
      xy += dx * dy;
      xz += dx * dz;
      yy += dy * dy;
      yz += dy * dz;
      zz += dz * dz;
    }
    return Sums{{xx, xy, xz, yy, yz, zz}};
  });
  const double xx = second.value[0] / n, xy = second.value[1] / n, xz = second.value[2] / n,
               yy = second.value[3] / n, yz = second.value[4] / n, zz = second.value[5] / n;
  g.determinant = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
  // Centres in a plane or on a line (one layer, two or three particles) leave det G at rounding noise
  // rather than 0 unless the plane passes through 0: below 1e-12 of (tr G / 3)^3 it is 0, no volume.
  const double scale = (xx + yy + zz) / 3;
  if (!(g.determinant > 1e-12 * scale * scale * scale))
    g.determinant = 0;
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
