// Volume measures of a particle compact (paper Sect. 3: densification (D - D0)/D0 = V0/V - 1).
#pragma once

#include "neighbours.h"

namespace sinter {

struct Gyration {
  double centre[3] = {0, 0, 0}; // <r>
  double determinant = 0;       // det G, G = <(r - <r>)(r - <r>)^T>
};

// Centroid and gyration tensor determinant of the centres, summed on `threads` threads (the same for any
// number). For a compact that keeps its shape, V is proportional to sqrt(det G); centres in a plane or on
// a line give 0.
Gyration gyration(const Points &points, unsigned threads = 1);

// Volume of the convex hull of the centres (qhull); 0 when the centres are fewer than 4 or coplanar.
double hull_volume(const Points &points);

} // namespace sinter
