// Volume measures of a particle compact (paper Sect. 3: densification (D - D0)/D0 = V0/V - 1).
#pragma once

#include "neighbours.h"

namespace sinter {

// Determinant of the gyration tensor G = <(r - <r>)(r - <r>)^T> of the centres. For a compact that keeps
// its shape, V is proportional to sqrt(det G).
double gyration_determinant(const Points &points);

// Volume of the convex hull of the centres (qhull); 0 when the centres are fewer than 4 or coplanar.
double hull_volume(const Points &points);

} // namespace sinter
