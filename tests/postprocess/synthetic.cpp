#include "synthetic.h"

#include <charconv>
#include <cmath>
#include <random>

namespace sinter::test {

Frame lattice_frame(std::size_t n, double spacing, double radius, std::uint64_t seed) {
  Frame f;
  f.resize(n);
  f.type.assign(n, 1);
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05 * spacing, 0.05 * spacing);
  const double half = 0.5 * static_cast<double>(side - 1) * spacing;
  for (std::size_t i = 0; i < n; ++i) {
    f.id[i] = static_cast<std::int64_t>(i + 1);
    f.x[i] = static_cast<double>(i % side) * spacing - half + jitter(rng);
    f.y[i] = static_cast<double>(i / side % side) * spacing - half + jitter(rng);
    f.z[i] = static_cast<double>(i / side / side) * spacing - half + jitter(rng);
    f.radius[i] = radius;
  }
  Box box;
  const double extent = half + spacing;
  box.lo = {-extent, -extent, -extent};
  box.hi = {extent, extent, extent};
  f.box = box;
  return f;
}

Frame shrunk(const Frame &f, double s, const double c[3], std::int64_t step) {
  Frame g = f;
  g.step = step;
  for (std::size_t i = 0; i < f.size(); ++i) {
    g.x[i] = c[0] + s * (f.x[i] - c[0]);
    g.y[i] = c[1] + s * (f.y[i] - c[1]);
    g.z[i] = c[2] + s * (f.z[i] - c[2]);
  }
  return g;
}

namespace {

// Shortest round-trip text, or 6 significant digits like LIGGGHTS' "%g".
bool g_format = false;
void append(std::string &out, double v) {
  char text[32];
  out.append(text, g_format ? std::to_chars(text, text + sizeof text, v, std::chars_format::general, 6).ptr
                            : std::to_chars(text, text + sizeof text, v).ptr);
}

void append(std::string &out, std::int64_t v) {
  char text[24];
  out.append(text, std::to_chars(text, text + sizeof text, v).ptr);
}

} // namespace

std::string dump_text(const std::vector<Frame> &frames, const std::vector<std::string> &columns,
                      bool six_digits) {
  g_format = six_digits;
  std::string out;
  for (const Frame &f : frames) {
    const Box box = f.box.value_or(Box{});
    out += "ITEM: TIMESTEP\n" + std::to_string(f.step) + "\nITEM: NUMBER OF ATOMS\n" +
           std::to_string(f.size()) + "\n";
    if (f.box) {
      out += "ITEM: BOX BOUNDS";
      for (int d = 0; d < 3; ++d)
        out += box.periodic[d] ? " pp" : " ff";
      out += '\n';
      for (int d = 0; d < 3; ++d) {
        append(out, box.lo[d]);
        out += ' ';
        append(out, box.hi[d]);
        out += '\n';
      }
    }
    out += "ITEM: ATOMS";
    for (const auto &c : columns)
      out += " " + c;
    out += '\n';
    for (std::size_t i = 0; i < f.size(); ++i) {
      // Wrapped coordinate and image flag along d (LAMMPS convention: x = xu - ix * L).
      const auto wrap = [&](int d, double u, bool image) -> double {
        if (!box.periodic[d])
          return image ? 0 : u;
        const double flag = std::floor((u - box.lo[d]) / box.length(d));
        return image ? flag : u - flag * box.length(d);
      };
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const std::string &c = columns[k];
        if (k)
          out += ' ';
        const double *const u[3] = {&f.x[i], &f.y[i], &f.z[i]};
        if (c == "id")
          append(out, f.id[i]);
        else if (c == "type")
          append(out, std::int64_t{f.type.empty() ? 1 : f.type[i]});
        else if (c == "x" || c == "y" || c == "z")
          append(out, wrap(c[0] - 'x', *u[c[0] - 'x'], false));
        else if (c == "xu" || c == "yu" || c == "zu")
          append(out, *u[c[0] - 'x']);
        else if (c == "xs" || c == "ys" || c == "zs") // fractions of the box edges
          append(out,
                 (wrap(c[0] - 'x', *u[c[0] - 'x'], false) - box.lo[c[0] - 'x']) / box.length(c[0] - 'x'));
        else if (c == "xsu" || c == "ysu" || c == "zsu")
          append(out, (*u[c[0] - 'x'] - box.lo[c[0] - 'x']) / box.length(c[0] - 'x'));
        else if (c == "ix" || c == "iy" || c == "iz")
          append(out, static_cast<std::int64_t>(wrap(c[1] - 'x', *u[c[1] - 'x'], true)));
        else if (c == "radius")
          append(out, f.radius[i]);
        else if (c == "diameter")
          append(out, 2 * f.radius[i]);
        else // a stand-in for velocities, forces and the like
          append(out, 1e-3 * f.x[i] + 1e-4);
      }
      out += '\n';
    }
  }
  return out;
}

} // namespace sinter::test
