// Writes a synthetic sintering-like series as LIGGGHTS dump text (for the benchmark and manual tests):
//   sinter-post-gen N FRAMES FILE [SHRINK]
// N particles of radius 1e-5 on a jittered simple-cubic lattice of spacing 1.96 radii (overlapping
// neighbours), each frame shrunk about the origin by SHRINK (default 0.99) and jittered again.
#include "synthetic.h"

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

int main(int argc, char **argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: %s N FRAMES FILE [SHRINK]\n", argv[0]);
    return 2;
  }
  const auto n = std::stoul(argv[1]);
  const int frames = std::stoi(argv[2]);
  const double shrink = argc == 5 ? std::stod(argv[4]) : 0.99;
  const double radius = 1e-5, origin[3] = {0, 0, 0};
  const sinter::Frame first = sinter::test::lattice_frame(n, 1.96 * radius, radius, 1);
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
