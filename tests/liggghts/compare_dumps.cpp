// compare_dumps A B [--rtol R] [--atol A --columns x,y,z]: compares two LIGGGHTS text dumps of one
// frame (same columns, rows sorted by id) value by value: |a - b| <= R * max(|a|, |b|, 1e-3 * scale), the
// scale being the largest magnitude of the column and of the other components of its vector (x y z, vx vy
// vz, omegax omegay omegaz): a component a thousand times below the largest is a sum of cancelling terms,
// whose round-off (and solver error) depends on the summation order of each rank and is that of the vector;
// with --atol, |a - b| <= A on the listed columns. Also checks that the total momentum of A is zero to 1e-10
// of the sum of |m v| (Newton's third law: the sintering forces are pairwise opposite) when A has columns
// mass, vx, vy, vz and --momentum is given.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {
struct Dump {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

Dump read(const std::string &path) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << path << ": cannot open\n";
    std::exit(2);
  }
  Dump d;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("ITEM: ATOMS", 0) == 0)
      break;
  std::istringstream header(line.substr(11));
  for (std::string c; header >> c;)
    d.columns.push_back(c);
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<double> row;
    for (double v; fields >> v;)
      row.push_back(v);
    if (row.size() != d.columns.size()) {
      std::cerr << path << ": row with " << row.size() << " values for " << d.columns.size() << " columns\n";
      std::exit(2);
    }
    d.rows.push_back(row);
  }
  return d;
}

int column(const Dump &d, const std::string &name) {
  auto it = std::find(d.columns.begin(), d.columns.end(), name);
  return it == d.columns.end() ? -1 : static_cast<int>(it - d.columns.begin());
}

// Total momentum P and angular momentum L about the origin (spins I = 2/5 m r^2 included), with the
// sums of the magnitudes of their terms as scales.
struct Totals {
  double momentum[3] = {0, 0, 0}, angular[3] = {0, 0, 0};
  double momentum_scale = 0.0, angular_scale = 0.0;
};

Totals totals(const Dump &d) {
  const int m = column(d, "mass"), x = column(d, "x"), v = column(d, "vx"), w = column(d, "omegax"),
            r = column(d, "radius");
  if (m < 0 || x < 0 || v < 0) {
    std::cerr << "momentum checks need columns mass, x y z and vx vy vz\n";
    std::exit(2);
  }
  Totals t;
  for (const auto &row : d.rows) {
    const double *pos = &row[x], *vel = &row[v];
    const double p[3] = {row[m] * vel[0], row[m] * vel[1], row[m] * vel[2]};
    const double l[3] = {pos[1] * p[2] - pos[2] * p[1], pos[2] * p[0] - pos[0] * p[2],
                         pos[0] * p[1] - pos[1] * p[0]};
    const double inertia = (w >= 0 && r >= 0) ? 0.4 * row[m] * row[r] * row[r] : 0.0;
    for (int k = 0; k < 3; ++k) {
      const double spin = w >= 0 ? inertia * row[w + k] : 0.0;
      t.momentum[k] += p[k];
      t.angular[k] += l[k] + spin;
      t.momentum_scale += std::fabs(p[k]);
      t.angular_scale += std::fabs(l[k]) + std::fabs(spin);
    }
  }
  return t;
}

double distance(const double *a, const double *b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

} // namespace

// Largest |value| in column c and in the columns of the same vector (names equal but for a last x, y, z).
double vectorScale(const Dump &dump, std::size_t c) {
  auto stem = [](const std::string &name) {
    const char last = name.empty() ? ' ' : name.back();
    return (last == 'x' || last == 'y' || last == 'z') ? name.substr(0, name.size() - 1) : name;
  };
  double scale = 0.0;
  for (std::size_t k = 0; k < dump.columns.size(); ++k)
    if (stem(dump.columns[k]) == stem(dump.columns[c]))
      for (const auto &row : dump.rows)
        scale = std::max(scale, std::fabs(row[k]));
  return scale;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    std::cerr
        << "usage: compare_dumps A B [--rtol R] [--atol A --columns c1,c2] [--momentum] [--conserved]\n";
    return 2;
  }
  double rtol = 1e-10, atol = -1.0;
  bool momentum = false, conserved = false;
  std::string only;
  for (int k = 3; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--rtol" && k + 1 < argc)
      rtol = std::atof(argv[++k]);
    else if (arg == "--atol" && k + 1 < argc)
      atol = std::atof(argv[++k]);
    else if (arg == "--columns" && k + 1 < argc)
      only = "," + std::string(argv[++k]) + ",";
    else if (arg == "--momentum")
      momentum = true;
    else if (arg == "--conserved")
      conserved = true;
  }
  const Dump a = read(argv[1]), b = read(argv[2]);
  if (a.columns != b.columns || a.rows.size() != b.rows.size() || a.rows.empty()) {
    std::cerr << "the dumps differ in columns or number of atoms\n";
    return 1;
  }
  if (conserved) {
    const Totals ta = totals(a), tb = totals(b);
    const double dp = distance(ta.momentum, tb.momentum) / ta.momentum_scale;
    const double dl = distance(ta.angular, tb.angular) / ta.angular_scale;
    std::cout << "momentum change / sum |m v| = " << dp << ", angular momentum change / sum |L| = " << dl
              << "\n";
    return (dp < 1e-9 && dl < 1e-9) ? 0 : 1;
  }
  constexpr double kNearZero = 1e-3;
  double worst = 0.0;
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    if (!only.empty() && only.find("," + a.columns[c] + ",") == std::string::npos)
      continue;
    const double scale = vectorScale(a, c);
    for (std::size_t r = 0; r < a.rows.size(); ++r) {
      const double x = a.rows[r][c], y = b.rows[r][c];
      const double reference = std::max({std::fabs(x), std::fabs(y), kNearZero * scale});
      const double error = atol >= 0 ? std::fabs(x - y) : reference > 0 ? std::fabs(x - y) / reference : 0.0;
      const double tolerance = atol >= 0 ? atol : rtol;
      worst = std::max(worst, error);
      if (!(error <= tolerance)) {
        std::cerr << "row " << r + 1 << " column " << a.columns[c] << ": " << x << " vs " << y << " ("
                  << (atol >= 0 ? "absolute " : "relative ") << error << " > " << tolerance << ")\n";
        return 1;
      }
    }
  }
  std::cout << a.rows.size() << " atoms agree in " << (only.empty() ? "all columns" : only) << ", max "
            << (atol >= 0 ? "absolute" : "relative") << " difference " << worst << "\n";
  if (momentum) {
    const Totals t = totals(a);
    const double zero[3] = {0, 0, 0};
    const double drift = distance(t.momentum, zero) / t.momentum_scale;
    std::cout << "total momentum / sum |m v| = " << drift << "\n";
    if (!(drift < 1e-10))
      return 1;
  }
  return 0;
}
