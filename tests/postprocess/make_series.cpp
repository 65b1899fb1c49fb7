// Writes a synthetic sintering-like series as LIGGGHTS dump text (for the benchmark and manual tests):
//   sinter-post-gen N FRAMES FILE [SHRINK [ORDER]]
// N particles of radius 1e-5 on a jittered simple-cubic lattice of spacing 1.96 radii (overlapping
// neighbours), each frame shrunk about the origin by SHRINK (default 0.99) and jittered again. ORDER is
// the order of the particles in the file, the same for all frames: `lattice` (default; x fastest),
// `random` (a random permutation of the lines, ids with them) or `inserted` (that permutation of the
// positions with the ids 1..N in file order: what LIGGGHTS writes with dump_modify sort id for particles
// inserted at random places, as it numbers them in the order of insertion).
#include "synthetic.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <string>

int main(int argc, char **argv) {
  const std::string order = argc == 6 ? argv[5] : "lattice";
  if (argc < 4 || argc > 6 || (order != "lattice" && order != "random" && order != "inserted")) {
    std::fprintf(stderr, "usage: %s N FRAMES FILE [SHRINK [lattice|random|inserted]]\n", argv[0]);
    return 2;
  }
  const auto n = std::stoul(argv[1]);
  const int frames = std::stoi(argv[2]);
  const double shrink = argc >= 5 ? std::stod(argv[4]) : 0.99;
  const double radius = 1e-5, origin[3] = {0, 0, 0};
  sinter::Frame first = sinter::test::lattice_frame(n, 1.96 * radius, radius, 1);
  if (order != "lattice") {
    std::vector<std::size_t> permutation(n);
    std::iota(permutation.begin(), permutation.end(), 0);
    std::shuffle(permutation.begin(), permutation.end(), std::mt19937_64(3));
    const sinter::Frame lattice = first;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = permutation[k];
      first.id[k] = order == "random" ? lattice.id[i] : static_cast<std::int64_t>(k + 1);
      first.x[k] = lattice.x[i];
      first.y[k] = lattice.y[i];
      first.z[k] = lattice.z[i];
    }
  }
  std::ofstream out(argv[3], std::ios::binary);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0, 0.02 * radius);
  const std::vector<std::string> columns = {"id", "type", "x",  "y",  "z",  "ix", "iy",    "iz",
                                            "vx", "vy",   "vz", "fx", "fy", "fz", "radius"};
  double s = 1;
  for (int k = 0; k < frames; ++k, s *= shrink) {
    sinter::Frame f = sinter::test::shrunk(first, s, origin, 1000 * k);
    for (std::size_t i = 0; k > 0 && i < f.size(); ++i) {
      f.x[i] += noise(rng);
      f.y[i] += noise(rng);
      f.z[i] += noise(rng);
    }
    out << sinter::test::dump_text({f}, columns, true);
  }
  return out.good() ? 0 : 1;
}
