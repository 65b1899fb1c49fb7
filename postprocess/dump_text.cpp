#include "dump_text.h"

#include "parse_number.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

namespace sinter {

namespace {

// What an ATOMS column holds.
enum class Column { Skip, Id, Type, X, Y, Z, Xu, Yu, Zu, Ix, Iy, Iz, Radius, Diameter };

struct ColumnName {
  std::string_view name;
  Column column;
};
constexpr ColumnName kColumns[] = {{"id", Column::Id},
                                   {"type", Column::Type},
                                   {"x", Column::X},
                                   {"y", Column::Y},
                                   {"z", Column::Z},
                                   {"xu", Column::Xu},
                                   {"yu", Column::Yu},
                                   {"zu", Column::Zu},
                                   {"ix", Column::Ix},
                                   {"iy", Column::Iy},
                                   {"iz", Column::Iz},
                                   {"radius", Column::Radius},
                                   {"diameter", Column::Diameter}};

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_space(s.back()))
    s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated token of `s`; empty when none is left.
std::string_view next_token(std::string_view &s) {
  std::size_t i = 0;
  while (i < s.size() && is_space(s[i]))
    ++i;
  std::size_t j = i;
  while (j < s.size() && !is_space(s[j]))
    ++j;
  const std::string_view token = s.substr(i, j - i);
  s.remove_prefix(j);
  return token;
}

constexpr std::string_view kItem = "ITEM:";

bool is_item(std::string_view line) { return line.substr(0, kItem.size()) == kItem; }

// The plan for reading the atom lines of one frame, made from the ATOMS header.
struct Layout {
  std::vector<Column> columns;            // one per header name
  std::array<bool, 3> unwrapped_column{}; // xu/yu/zu read
  std::array<bool, 3> image_column{};     // ix/iy/iz read (only with x/y/z)
  bool has_type = false;
  bool has_diameter = false;
  bool images() const { return image_column[0] || image_column[1] || image_column[2]; }
};

Layout make_layout(std::string_view names, const LineReader &lines, std::string_view line) {
  Layout layout;
  std::array<bool, static_cast<int>(Column::Diameter) + 1> seen{};
  std::vector<std::string_view> all;
  for (std::string_view name = next_token(names); !name.empty(); name = next_token(names)) {
    if (std::find(all.begin(), all.end(), name) != all.end())
      lines.fail("duplicate column '" + std::string(name) + "'", line);
    all.push_back(name);
    Column c = Column::Skip;
    for (const auto &known : kColumns)
      if (known.name == name)
        c = known.column;
    seen[static_cast<int>(c)] = true;
    layout.columns.push_back(c);
  }
  const auto has = [&](Column c) { return seen[static_cast<int>(c)]; };
  if (!has(Column::Id))
    lines.fail("no 'id' column", line);
  const Column plain[3] = {Column::X, Column::Y, Column::Z};
  const Column unwrapped[3] = {Column::Xu, Column::Yu, Column::Zu};
  const Column image[3] = {Column::Ix, Column::Iy, Column::Iz};
  const char *const axis = "xyz";
  for (int d = 0; d < 3; ++d) {
    if (!has(plain[d]) && !has(unwrapped[d]))
      lines.fail(std::string("no '") + axis[d] + "' or '" + axis[d] + "u' column", line);
    layout.unwrapped_column[d] = has(unwrapped[d]);
    layout.image_column[d] = !has(unwrapped[d]) && has(image[d]);
  }
  if (!has(Column::Radius) && !has(Column::Diameter))
    lines.fail("no 'radius' or 'diameter' column", line);
  layout.has_diameter = !has(Column::Radius);
  layout.has_type = has(Column::Type);
  // Drop what is not used: x when xu is there, image flags of unwrapped axes, diameter next to radius.
  for (Column &c : layout.columns) {
    for (int d = 0; d < 3; ++d)
      if ((c == plain[d] && layout.unwrapped_column[d]) || (c == image[d] && !layout.image_column[d]))
        c = Column::Skip;
    if (c == Column::Diameter && !layout.has_diameter)
      c = Column::Skip;
  }
  return layout;
}

Box read_box(LineReader &lines, std::string_view flags_text) {
  Box box;
  std::string_view rest = flags_text;
  std::string_view token = next_token(rest);
  const bool triclinic = token == "xy";
  if (triclinic) {
    if (next_token(rest) != "xz" || next_token(rest) != "yz")
      lines.fail("expected 'xy xz yz' in triclinic box bounds", flags_text);
    token = next_token(rest);
  }
  // Old dumps have no boundary flags: then nothing is periodic.
  if (triclinic || !token.empty())
    for (int d = 0; d < 3; ++d) {
      if (token.empty())
        lines.fail("expected three boundary flags such as 'pp pp ff'", flags_text);
      box.periodic[d] = token == "pp";
      token = next_token(rest);
    }
  if (!token.empty())
    lines.fail("unexpected text after the boundary flags", flags_text);
  double bounds[3][3] = {};
  for (auto &row : bounds) {
    std::string_view line;
    if (!lines.next(line))
      lines.fail("unexpected end of file in ITEM: BOX BOUNDS", "");
    std::string_view fields = line;
    const int count = triclinic ? 3 : 2;
    for (int k = 0; k < count; ++k)
      if (!parse_double(next_token(fields), row[k]))
        lines.fail(triclinic ? "expected 'lo hi tilt' numbers" : "expected 'lo hi' numbers", line);
    if (!trim(fields).empty())
      lines.fail("unexpected text after the box bounds", line);
    if (!(row[0] < row[1]))
      lines.fail("expected lo < hi", line);
  }
  box.xy = bounds[0][2];
  box.xz = bounds[1][2];
  box.yz = bounds[2][2];
  // Triclinic dumps give the bounding box of the tilted cell; remove the tilt extents (LAMMPS convention).
  const double xshift_lo = std::min({0.0, box.xy, box.xz, box.xy + box.xz});
  const double xshift_hi = std::max({0.0, box.xy, box.xz, box.xy + box.xz});
  box.lo = {bounds[0][0] - xshift_lo, bounds[1][0] - std::min(0.0, box.yz), bounds[2][0]};
  box.hi = {bounds[0][1] - xshift_hi, bounds[1][1] - std::max(0.0, box.yz), bounds[2][1]};
  for (int d = 0; d < 3; ++d)
    if (!(box.hi[d] > box.lo[d]))
      lines.fail("tilt factors larger than the box", flags_text);
  return box;
}

std::int64_t read_integer_line(LineReader &lines, std::string_view item) {
  std::string_view line;
  if (!lines.next(line))
    lines.fail("unexpected end of file after ITEM: " + std::string(item), "");
  std::int64_t value = 0;
  if (!parse_integer(trim(line), value) || value < 0)
    lines.fail("expected a non-negative integer after ITEM: " + std::string(item), line);
  return value;
}

// Reads the n atom lines, block by block as the line buffer holds them, each block parsed on `threads`
// threads (rows of different lines are independent).
void read_atoms(LineReader &lines, const Layout &layout, std::size_t n, Frame &frame, unsigned threads) {
  // Storage grows with the lines actually read, so a bogus atom count cannot exhaust memory.
  std::vector<int> image[3];
  const auto reserve = [&](std::size_t size) {
    frame.resize(size);
    frame.type.resize(layout.has_type ? size : 0);
    for (int d = 0; d < 3; ++d)
      image[d].resize(layout.image_column[d] ? size : 0);
  };
  reserve(0);
  const std::size_t ncolumns = layout.columns.size();
  // Parses atom line `line` (line number `number`) into row i.
  const auto parse = [&](std::string_view line, std::size_t i, std::size_t number) {
    if (is_item(line))
      lines.fail_at(
          number, "ITEM: ATOMS announced " + std::to_string(n) + " atoms, found " + std::to_string(i), line);
    std::string_view rest = line;
    for (std::size_t c = 0; c < ncolumns; ++c) {
      const std::string_view token = next_token(rest);
      if (token.empty())
        lines.fail_at(number, "expected " + std::to_string(ncolumns) + " columns, found " + std::to_string(c),
                      line);
      bool ok = true;
      switch (layout.columns[c]) {
      case Column::Skip:
        break;
      case Column::Id:
        ok = parse_integer(token, frame.id[i]);
        break;
      case Column::Type:
        ok = parse_integer(token, frame.type[i]);
        break;
      case Column::X:
      case Column::Xu:
        ok = parse_double(token, frame.x[i]);
        break;
      case Column::Y:
      case Column::Yu:
        ok = parse_double(token, frame.y[i]);
        break;
      case Column::Z:
      case Column::Zu:
        ok = parse_double(token, frame.z[i]);
        break;
      case Column::Ix:
        ok = parse_integer(token, image[0][i]);
        break;
      case Column::Iy:
        ok = parse_integer(token, image[1][i]);
        break;
      case Column::Iz:
        ok = parse_integer(token, image[2][i]);
        break;
      case Column::Radius:
      case Column::Diameter:
        ok = parse_double(token, frame.radius[i]) && frame.radius[i] > 0;
        break;
      }
      if (!ok)
        lines.fail_at(number, "bad value '" + std::string(token) + "' in column " + std::to_string(c + 1),
                      line);
    }
    if (!trim(rest).empty())
      lines.fail_at(number, "more than " + std::to_string(ncolumns) + " columns", line);
  };

  constexpr std::size_t kLinesPerThread = 4096;
  std::vector<std::string_view> block;
  for (std::size_t i = 0; i < n;) {
    const std::size_t count = lines.next_lines(n - i, block);
    if (count == 0)
      lines.fail("unexpected end of file: ITEM: ATOMS announced " + std::to_string(n) + " atoms, found " +
                     std::to_string(i),
                 "");
    if (i + count > frame.size())
      reserve(std::min(n, std::max(i + count, 2 * frame.size())));
    const std::size_t first_number = lines.line_number() + 1 - count;
    const std::size_t parts = std::clamp<std::size_t>(count / kLinesPerThread, 1, threads);
    std::vector<std::exception_ptr> errors(parts);
    const auto work = [&](std::size_t part) {
      try {
        for (std::size_t b = count * part / parts; b < count * (part + 1) / parts; ++b)
          parse(block[b], i + b, first_number + b);
      } catch (...) {
        errors[part] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t part = 1; part < parts; ++part)
      pool.emplace_back(work, part);
    work(0);
    for (auto &thread : pool)
      thread.join();
    for (const auto &error : errors) // the first bad line wins
      if (error)
        std::rethrow_exception(error);
    i += count;
  }
  if (layout.has_diameter)
    for (double &r : frame.radius)
      r *= 0.5;
  if (layout.images()) {
    const Box &b = *frame.box;
    const auto flag = [&](int d, std::size_t i) { return image[d].empty() ? 0.0 : double(image[d][i]); };
    for (std::size_t i = 0; i < n; ++i) {
      const double ix = flag(0, i), iy = flag(1, i), iz = flag(2, i);
      frame.x[i] += ix * b.length(0) + iy * b.xy + iz * b.xz;
      frame.y[i] += iy * b.length(1) + iz * b.yz;
      frame.z[i] += iz * b.length(2);
    }
  }
  frame.unwrapped = true;
  if (frame.box)
    for (int d = 0; d < 3; ++d)
      if (frame.box->periodic[d] && !layout.unwrapped_column[d] && !layout.image_column[d])
        frame.unwrapped = false;
}

} // namespace

TextDumpReader::TextDumpReader(std::unique_ptr<ByteSource> source, std::string name, unsigned threads)
    : lines_(std::move(source), std::move(name)), threads_(std::max(1u, threads)) {}

TextDumpReader::TextDumpReader(const std::string &path, unsigned threads)
    : TextDumpReader(open_file(path), path, threads) {}

bool TextDumpReader::next(Frame &frame) {
  std::string_view line;
  do {
    if (!lines_.next(line))
      return false;
  } while (trim(line).empty());
  if (trim(line) != "ITEM: TIMESTEP")
    lines_.fail("expected 'ITEM: TIMESTEP' at the start of a frame", line);
  frame.source = lines_.name();
  frame.step = read_integer_line(lines_, "TIMESTEP");
  frame.box.reset();
  std::int64_t natoms = -1;
  while (lines_.next(line)) {
    if (!is_item(line))
      lines_.fail("expected an 'ITEM:' line", line);
    std::string_view rest = line.substr(kItem.size());
    const std::string_view header = trim(rest);
    if (header == "TIMESTEP")
      lines_.fail("ITEM: TIMESTEP before the ITEM: ATOMS of the previous frame", line);
    if (header == "NUMBER OF ATOMS") {
      natoms = read_integer_line(lines_, "NUMBER OF ATOMS");
    } else if (header == "BOX BOUNDS" || header.substr(0, 11) == "BOX BOUNDS ") {
      frame.box = read_box(lines_, trim(header.substr(10)));
    } else if (header.substr(0, 5) == "ATOMS" && (header.size() == 5 || is_space(header[5]))) {
      if (natoms < 0)
        lines_.fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS", line);
      const Layout layout = make_layout(header.substr(5), lines_, line);
      if (layout.images() && !frame.box)
        lines_.fail("image flags ix/iy/iz need ITEM: BOX BOUNDS before ITEM: ATOMS", line);
      read_atoms(lines_, layout, static_cast<std::size_t>(natoms), frame, threads_);
      return true;
    } else {
      // Unknown section: skip its lines up to the next ITEM:.
      bool more = false;
      while ((more = lines_.next(line)) && !is_item(line)) {
      }
      if (more)
        lines_.unread();
    }
  }
  lines_.fail("unexpected end of file before ITEM: ATOMS", "");
}

} // namespace sinter
