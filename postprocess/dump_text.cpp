#include "dump_text.h"

#include "byte_words.h"
#include "cpu.h"
#include "format.h"
#include "parallel.h"
#include "parse_number.h"
#include "token_index.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <future>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sinter {

namespace {

// What an ATOMS column holds.
enum class Column {
  Skip,
  Id,
  Type,
  X,
  Y,
  Z,
  Xu,
  Yu,
  Zu,
  Xs,
  Ys,
  Zs,
  Xsu,
  Ysu,
  Zsu,
  Ix,
  Iy,
  Iz,
  Radius,
  Diameter
};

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
                                   {"xs", Column::Xs},
                                   {"ys", Column::Ys},
                                   {"zs", Column::Zs},
                                   {"xsu", Column::Xsu},
                                   {"ysu", Column::Ysu},
                                   {"zsu", Column::Zsu},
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

// The section an ITEM: line names, its words joined by single blanks (LAMMPS writes "BOX BOUNDS" and
// "NUMBER OF ATOMS" with one, but tabs or runs of blanks name the same section), and the text after
// them (the boundary flags, the column names), trimmed.
struct Section {
  std::string name;
  std::string_view rest;
};
Section section_of(std::string_view line) {
  std::string_view rest = line.substr(kItem.size());
  Section section{std::string(next_token(rest)), rest};
  for (const std::string_view name : {"NUMBER OF ATOMS", "BOX BOUNDS"}) {
    std::string_view words = name, after = rest;
    bool all = next_token(words) == section.name;
    for (std::string_view word = next_token(words); all && !word.empty(); word = next_token(words))
      all = next_token(after) == word;
    if (all)
      section = {std::string(name), after};
  }
  section.rest = trim(section.rest);
  return section;
}

// Whether a section is one of a frame's.
bool is_frame_section(const Section &section) {
  return section.name == "TIMESTEP" || section.name == "NUMBER OF ATOMS" || section.name == "BOX BOUNDS" ||
         section.name == "ATOMS";
}

// Skips the lines of an unknown section (its ITEM: line read) up to the next ITEM: line.
void skip_section(LineReader &lines) {
  std::string_view line;
  bool more = false;
  while ((more = lines.next(line)) && !is_item(line)) {
  }
  if (more)
    lines.unread();
}

// The plan for reading the atom lines of one frame, made from the ATOMS header.
struct Layout {
  std::vector<Column> columns;            // one per header name
  std::vector<std::string> names;         // the header names
  std::array<bool, 3> unwrapped_column{}; // xu/yu/zu or xsu/ysu/zsu read
  std::array<bool, 3> image_column{};     // ix/iy/iz read (only with x/y/z or xs/ys/zs)
  bool scaled = false;                    // the positions are fractions of the box edges
  bool has_type = false;
  bool has_diameter = false;
  bool images() const { return image_column[0] || image_column[1] || image_column[2]; }
};

// `box`: the frame's box bounds, if read before the ATOMS header. Without `read_types` the type column is
// skipped like an unknown one.
Layout make_layout(std::string_view names, const LineReader &lines, std::string_view line, const Box *box,
                   bool read_types) {
  Layout layout;
  std::array<bool, static_cast<int>(Column::Diameter) + 1> seen{};
  for (std::string_view name = next_token(names); !name.empty(); name = next_token(names)) {
    if (std::find(layout.names.begin(), layout.names.end(), name) != layout.names.end())
      lines.fail("duplicate column '" + std::string(name) + "'", line);
    layout.names.emplace_back(name);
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
  // Positions by LAMMPS' names, of one kind along all three axes (a scaled position needs the other two
  // in a tilted box): kinds[scaled][wrapped][axis], unscaled xu (else x) or scaled xsu (else xs). When
  // both kinds are there, the one unwrapped along more axes wins, the unscaled one on a tie; a kind is
  // unwrapped along an axis by its u column, by image flags, or when the axis is not periodic.
  const Column kinds[2][2][3] = {
      {{Column::Xu, Column::Yu, Column::Zu}, {Column::X, Column::Y, Column::Z}},
      {{Column::Xsu, Column::Ysu, Column::Zsu}, {Column::Xs, Column::Ys, Column::Zs}}};
  const Column image[3] = {Column::Ix, Column::Iy, Column::Iz};
  const char *const axis = "xyz";
  const auto along = [&](int kind, int d) { return has(kinds[kind][0][d]) || has(kinds[kind][1][d]); };
  const auto complete = [&](int kind) { return along(kind, 0) && along(kind, 1) && along(kind, 2); };
  const auto unwrapped_axes = [&](int kind) {
    int axes = 0;
    for (int d = 0; d < 3; ++d)
      axes += has(kinds[kind][0][d]) || has(image[d]) || box == nullptr || !box->periodic[d];
    return axes;
  };
  for (int d = 0; d < 3; ++d)
    if (!along(0, d) && !along(1, d))
      lines.fail(std::string("no '") + axis[d] + "', '" + axis[d] + "u', '" + axis[d] + "s' or '" + axis[d] +
                     "su' column",
                 line);
  if (!complete(0) && !complete(1))
    lines.fail("the positions mix scaled columns (xs/xsu, ys/ysu, zs/zsu) with unscaled ones (x/xu, y/yu, "
               "z/zu): give all three of one kind",
               line);
  const int kind = complete(0) && (!complete(1) || unwrapped_axes(0) >= unwrapped_axes(1)) ? 0 : 1;
  layout.scaled = kind == 1;
  Column position[3];
  for (int d = 0; d < 3; ++d) {
    layout.unwrapped_column[d] = has(kinds[kind][0][d]);
    position[d] = kinds[kind][layout.unwrapped_column[d] ? 0 : 1][d];
    // Image flags count only along periodic axes (LAMMPS keeps them 0 along the others): skipped there.
    if (!layout.unwrapped_column[d] && has(image[d]) && box == nullptr)
      lines.fail("image flags ix/iy/iz need ITEM: BOX BOUNDS before ITEM: ATOMS", line);
    layout.image_column[d] = !layout.unwrapped_column[d] && has(image[d]) && box->periodic[d];
  }
  if (layout.scaled && box == nullptr)
    lines.fail("scaled positions xs/xsu, ys/ysu, zs/zsu need ITEM: BOX BOUNDS before ITEM: ATOMS", line);
  if (!has(Column::Radius) && !has(Column::Diameter))
    lines.fail("no 'radius' or 'diameter' column", line);
  layout.has_diameter = !has(Column::Radius);
  layout.has_type = has(Column::Type) && read_types;
  // Drop what is not used: the positions of the other kinds (x when xu is there), image flags of unwrapped
  // axes, diameter next to radius, types not asked for.
  for (Column &c : layout.columns) {
    for (int d = 0; d < 3; ++d) {
      const bool other_position =
          (c == kinds[0][0][d] || c == kinds[0][1][d] || c == kinds[1][0][d] || c == kinds[1][1][d]) &&
          c != position[d];
      if (other_position || (c == image[d] && !layout.image_column[d]))
        c = Column::Skip;
    }
    if ((c == Column::Diameter && !layout.has_diameter) || (c == Column::Type && !layout.has_type))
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
  // Old dumps have no boundary flags (orthogonal or triclinic): then nothing is periodic.
  if (!token.empty())
    for (int d = 0; d < 3; ++d) {
      if (token.empty())
        lines.fail("expected three boundary flags such as 'pp pp ff'", flags_text);
      // LAMMPS' flags: one letter per side, p (periodic, on both sides), f, s or m.
      const auto side = [](char c) { return c == 'f' || c == 's' || c == 'm'; };
      if (token != "pp" && !(token.size() == 2 && side(token[0]) && side(token[1])))
        lines.fail(std::string("bad boundary flag '") + std::string(token) + "' along " + "xyz"[d] +
                       " (accepted: pp, or two of f, s, m such as ff or fm)",
                   flags_text);
      box.periodic[d] = token == "pp";
      token = next_token(rest);
    }
  if (!token.empty())
    lines.fail("unexpected text after the boundary flags", flags_text);
  double bounds[3][3] = {};
  std::string row_text[3];
  std::size_t row_line[3] = {};
  for (int d = 0; d < 3; ++d) {
    double(&row)[3] = bounds[d];
    std::string_view line;
    if (!lines.next(line))
      lines.fail("unexpected end of file in ITEM: BOX BOUNDS", "");
    std::string_view fields = line;
    const int count = triclinic ? 3 : 2;
    for (int k = 0; k < count; ++k)
      if (!parse_double(next_token(fields), row[k]) || !length_in_range(row[k]))
        lines.fail(std::string(triclinic ? "expected 'lo hi tilt' numbers" : "expected 'lo hi' numbers") +
                       " (each " + kLengthRange + ")",
                   line);
    if (!trim(fields).empty())
      lines.fail("unexpected text after the box bounds", line);
    if (!(row[0] < row[1]))
      lines.fail("expected lo < hi", line);
    row_text[d] = line;
    row_line[d] = lines.line_number();
  }
  box.xy = bounds[0][2];
  box.xz = bounds[1][2];
  box.yz = bounds[2][2];
  // Triclinic dumps give the bounding box of the tilted cell; remove the tilt extents (LAMMPS convention).
  const double xshift_lo = std::min({0.0, box.xy, box.xz, box.xy + box.xz});
  const double xshift_hi = std::max({0.0, box.xy, box.xz, box.xy + box.xz});
  box.lo = {bounds[0][0] - xshift_lo, bounds[1][0] - std::min(0.0, box.yz), bounds[2][0]};
  box.hi = {bounds[0][1] - xshift_hi, bounds[1][1] - std::max(0.0, box.yz), bounds[2][1]};
  // Along z no tilt is removed, and lo < hi holds.
  for (int d = 0; d < 2; ++d)
    if (!(box.hi[d] > box.lo[d])) {
      const std::string tilts = d == 0 ? "xy = " + format_number(box.xy) + ", xz = " + format_number(box.xz)
                                       : "yz = " + format_number(box.yz);
      lines.fail_at(
          row_line[d],
          std::string("tilt factors as large as the box along ") + "xyz"[d] + " (" + tilts +
              "): its bounds, those of the tilted cell's bounding box, less their extent leave lo >= hi",
          row_text[d]);
    }
  return box;
}

std::int64_t read_integer_line(LineReader &lines, std::string_view item) {
  std::string_view line;
  if (!lines.next(line))
    lines.fail("unexpected end of file after ITEM: " + std::string(item), "");
  std::int64_t value = 0;
  if (!parse_integer(trim(line), value) || value < 0)
    lines.fail("expected a non-negative integer (at most 9223372036854775807) after ITEM: " +
                   std::string(item),
               line);
  return value;
}

// The classes of characters for splitting atom lines into fields: fields are separated by blanks; a
// line ends at '\n' (after which the reader guarantees nothing) or at a '\r' right before it.
enum CharClass : unsigned char { kToken, kBlank, kNewline, kReturn };
constexpr std::array<unsigned char, 256> kCharClass = [] {
  std::array<unsigned char, 256> classes{};
  classes[' '] = classes['\t'] = kBlank;
  classes['\n'] = kNewline;
  classes['\r'] = kReturn;
  return classes;
}();
unsigned char char_class(char c) { return kCharClass[static_cast<unsigned char>(c)]; }

bool at_line_end(const char *p) { return *p == '\n' || (*p == '\r' && p[1] == '\n'); }
bool at_field_end(const char *p) { return char_class(*p) == kBlank || at_line_end(p); }
const char *skip_blanks(const char *p) {
  while (char_class(*p) == kBlank)
    ++p;
  return p;
}
// The end of the field that starts at `p`, in text readable up to `limit`: 8 bytes at a time while none
// of them is a blank or a control character (below '!'), then byte by byte.
const char *field_end(const char *p, const char *limit) {
  for (; limit - p >= 8; p += 8)
    if (const std::uint64_t low = bytes_below_33(load_word(p)); low != 0) {
      p += __builtin_ctzll(low) / 8;
      break;
    }
  while (char_class(*p) == kToken || (*p == '\r' && p[1] != '\n'))
    ++p;
  return p;
}
// "ITEM:" at the start of a line (the comparison stops at the line's '\n').
bool starts_item(const char *p) {
  for (const char c : kItem)
    if (*p++ != c)
      return false;
  return true;
}

// One step of parsing an atom line: a run of skipped columns or one value.
struct Field {
  enum Kind { Skip, Id, Int, Real, Positive } kind = Skip;
  std::size_t column = 0; // of the first column (from 0)
  std::size_t count = 1;  // columns skipped
  std::string_view name;  // in the header
  std::int64_t *id = nullptr;
  int *integer = nullptr;
  double *real = nullptr;
};

// Parses atom lines into the arrays of a frame, with the error messages of the reader.
class AtomLineParser {
public:
  AtomLineParser(const LineReader &lines, std::size_t announced, std::size_t columns,
                 std::vector<Field> fields)
      : lines_(lines), announced_(announced), columns_(columns), fields_(std::move(fields)) {
    for (const Field &f : fields_)
      if (f.kind != Field::Skip)
        values_.push_back(f);
  }

  // Parses the lines of [text, end), each ending in '\n', but at most `max`, into rows `row`, `row` + 1,
  // ...; the first is line number `number`. Returns the end of the last line parsed; `count` becomes
  // their number. Block by block of whole lines; a line longer than a block is read on its own.
  const char *parse(const char *text, const char *end, std::size_t max, std::size_t row, std::size_t number,
                    std::size_t &count) const {
    TokenIndex index;
    for (count = 0; count < max && text != end;) {
      const char *block_end = end;
      if (static_cast<std::size_t>(end - text) > kBlock) {
        const void *newline = ::memrchr(text, '\n', kBlock);
        if (newline == nullptr) {
          text = parse_line(text, end, row + count, number + count);
          ++count;
          continue;
        }
        block_end = static_cast<const char *>(newline) + 1;
      }
      std::size_t parsed = 0;
      text = parse_block(text, block_end, end, max - count, row + count, number + count, index, parsed);
      count += parsed;
    }
    return text;
  }

private:
  // Bytes per block: the text and its index stay in the first-level cache between the two passes.
  static constexpr std::size_t kBlock = std::size_t{1} << 15;
  static_assert(kBlock <= TokenIndex::kMaxBlock);

  // Parses the lines of [first, last), which ends in '\n', but at most `max`, as `parse` does. First the
  // fields of the block are found 64 bytes at a time. When every line has as many fields as columns,
  // the values are read column by column where they start (a tight loop per column); otherwise, or when
  // a value is bad or the block holds a '\r', the block goes through parse_line, which reports the first
  // bad line. Both ways split a line into the same fields.
  const char *parse_block(const char *first, const char *last, const char *limit, std::size_t max,
                          std::size_t row, std::size_t number, TokenIndex &index, std::size_t &count) const {
    index_tokens(first, static_cast<std::size_t>(last - first), index);
    count = std::min(max, index.lines);
    if (!index.carriage_return && every_line_has_all_columns(first, index, count) &&
        std::all_of(values_.begin(), values_.end(), [&](const Field &f) {
          return read_column(f, first, index.field_starts.data(), limit, row, count);
        }))
      return first + index.line_ends[count - 1] + 1;
    const char *line = first;
    for (std::size_t k = 0; k < count; ++k)
      line = parse_line(line, limit, row + k, number + k);
    return line;
  }

  // True when each of the first `lines` lines of the indexed block has exactly one field per column and
  // does not start with 'I' (as ITEM: does): then field c of line k is field k * columns + c.
  bool every_line_has_all_columns(const char *first, const TokenIndex &index, std::size_t lines) const {
    if (index.fields < lines * columns_)
      return false;
    const std::uint32_t *const starts = index.field_starts.data();
    for (std::size_t k = 0; k < lines; ++k) {
      const std::size_t next = (k + 1) * columns_;
      if (starts[next - 1] > index.line_ends[k] ||
          (next < index.fields && starts[next] < index.line_ends[k]) || first[starts[k * columns_]] == 'I')
        return false;
    }
    return true;
  }

  // Reads the values of field `f` (not Skip) of `lines` lines laid out as every_line_has_all_columns
  // says into rows `row`, `row` + 1, ...; false at the first bad one.
  bool read_column(const Field &f, const char *first, const std::uint32_t *starts, const char *limit,
                   std::size_t row, std::size_t lines) const {
    switch (f.kind) {
    case Field::Skip:
      break;
    case Field::Id:
      return read_values<Field::Id>(f, first, starts, limit, row, lines);
    case Field::Int:
      return read_values<Field::Int>(f, first, starts, limit, row, lines);
    case Field::Real:
      return read_values<Field::Real>(f, first, starts, limit, row, lines);
    case Field::Positive:
      return read_repeating_column(f, first, starts, limit, row, lines);
    }
    return false;
  }

  // read_column for fields of kind kKind: one tight loop, the value read inline.
  template <Field::Kind kKind>
  bool read_values(const Field &f, const char *first, const std::uint32_t *starts, const char *limit,
                   std::size_t row, std::size_t lines) const {
    const std::uint32_t *start = starts + f.column;
    for (std::size_t k = 0; k < lines; ++k, start += columns_)
      if (read_value_of<kKind>(f, first + *start, limit, row + k) == nullptr)
        return false;
    return true;
  }

  // read_column for a column whose text often repeats from line to line, as the radius of equal spheres
  // does: a field shorter than 8 bytes that has the same text and separator as the last one read takes
  // its value (the separator was a valid field end then, so it is now: there is no '\r', which ends a
  // field only before '\n', in the blocks read by column).
  bool read_repeating_column(const Field &f, const char *first, const std::uint32_t *starts,
                             const char *limit, std::size_t row, std::size_t lines) const {
    const std::uint32_t *start = starts + f.column;
    std::uint64_t last_text = 0; // of the last field read, 0 for none
    for (std::size_t k = 0; k < lines; ++k, start += columns_) {
      const char *const token = first + *start;
      const std::uint64_t text = limit - token >= 8 ? short_field_text(load_word(token)) : 0;
      if (text != 0 && text == last_text) {
        f.real[row + k] = f.real[row + k - 1];
        continue;
      }
      if (read_value_of<Field::Positive>(f, token, limit, row + k) == nullptr)
        return false;
      last_text = text;
    }
    return true;
  }

  // The bytes of a field that starts the word `w` and the low 7 bits of the separator after it (which
  // tell the separators below 33 apart), the rest 0; 0 when the field fills the word.
  static std::uint64_t short_field_text(std::uint64_t w) {
    const std::uint64_t separators = bytes_below_33(w);
    return separators == 0 ? 0 : w & ((separators & (0 - separators)) - 1);
  }

  // Reads the value of field `f` (not Skip) at `token` into row `row`. Returns the end of the field, or
  // nullptr when the field is not a valid value.
  static const char *read_value(const Field &f, const char *token, const char *limit, std::size_t row) {
    switch (f.kind) {
    case Field::Skip:
      break;
    case Field::Id:
      return read_value_of<Field::Id>(f, token, limit, row);
    case Field::Int:
      return read_value_of<Field::Int>(f, token, limit, row);
    case Field::Real:
      return read_value_of<Field::Real>(f, token, limit, row);
    case Field::Positive:
      return read_value_of<Field::Positive>(f, token, limit, row);
    }
    return nullptr;
  }

  // read_value for a field of kind kKind.
  template <Field::Kind kKind>
  [[gnu::always_inline]] static const char *read_value_of(const Field &f, const char *token,
                                                          const char *limit, std::size_t row) {
    const char *p = nullptr;
    if constexpr (kKind == Field::Id) {
      p = scan_integer(token, f.id[row]);
    } else if constexpr (kKind == Field::Int) {
      p = scan_integer(token, f.integer[row]);
    } else {
      p = scan_double(token, limit, f.real[row]);
      const double v = f.real[row];
      if (p != nullptr && !(kKind == Field::Positive ? size_in_range(v) : length_in_range(v)))
        return nullptr;
    }
    return p != nullptr && at_field_end(p) ? p : nullptr;
  }

  // Parses one line byte by byte and returns the start of the next line.
  const char *parse_line(const char *line, const char *limit, std::size_t row, std::size_t number) const {
    if (starts_item(line))
      fail(line, number,
           "ITEM: ATOMS announced " + std::to_string(announced_) + " atoms, found " + std::to_string(row));
    const char *p = line;
    for (const Field &f : fields_) {
      for (std::size_t k = 0; k < f.count; ++k) {
        p = skip_blanks(p);
        if (at_line_end(p))
          fail(line, number,
               "expected " + std::to_string(columns_) + " columns, found " + std::to_string(f.column + k));
        const char *const token = p;
        p = f.kind == Field::Skip ? field_end(p, limit) : read_value(f, token, limit, row);
        if (p == nullptr)
          fail(line, number,
               "bad value '" + printable({token, static_cast<std::size_t>(field_end(token, limit) - token)}) +
                   "' in column " + std::to_string(f.column + k + 1) + " (" + std::string(f.name) +
                   "; accepted: " + accepted(f.kind) + ")");
      }
    }
    p = skip_blanks(p);
    if (!at_line_end(p))
      fail(line, number, "more than " + std::to_string(columns_) + " columns");
    return p + (*p == '\r' ? 2 : 1);
  }

  // What a field of kind `kind` takes, for the error messages.
  static const char *accepted(Field::Kind kind) {
    switch (kind) {
    case Field::Id:
      return "an integer from -9223372036854775808 to 9223372036854775807";
    case Field::Int:
      return "an integer from -2147483648 to 2147483647";
    case Field::Positive:
      return kSizeRange;
    case Field::Skip:
    case Field::Real:
      break;
    }
    return kLengthRange;
  }

  [[noreturn]] void fail(const char *line, std::size_t number, const std::string &what) const {
    const char *end = line;
    while (*end != '\n')
      ++end;
    if (end != line && end[-1] == '\r')
      --end;
    lines_.fail_at(number, what, std::string_view(line, static_cast<std::size_t>(end - line)));
  }

  const LineReader &lines_;
  std::size_t announced_, columns_;
  std::vector<Field> fields_; // all columns, runs of skipped ones merged
  std::vector<Field> values_; // the fields read
};

// The number of '\n' in [first, last): whole blocks in a loop the compiler vectorises, then the tail.
std::size_t count_lines_portable(const char *first, const char *last) {
  constexpr std::ptrdiff_t kBlock = 128; // its count fits the 8-bit counter
  std::size_t lines = 0;
  for (; last - first >= kBlock; first += kBlock) {
    unsigned char newlines = 0;
    for (std::ptrdiff_t k = 0; k < kBlock; ++k)
      newlines += first[k] == '\n';
    lines += newlines;
  }
  for (; first != last; ++first)
    lines += *first == '\n';
  return lines;
}

#if defined(__x86_64__)
// count_lines_portable 64 bytes at a time, prefetching as the token index does.
[[gnu::target("avx2,popcnt")]] std::size_t count_lines_avx2(const char *first, const char *last) {
  const __m256i newline = _mm256_set1_epi8('\n');
  std::size_t lines = 0;
  for (; last - first >= 64; first += 64) {
    __builtin_prefetch(first + kPrefetchDistance);
    const __m256i low = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(first)),
                  high = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(first + 32));
    lines += static_cast<std::size_t>(
        __builtin_popcount(static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(low, newline)))) +
        __builtin_popcount(static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(high, newline)))));
  }
  return lines + count_lines_portable(first, last);
}
#endif

// The number of '\n' in [first, last): count_lines_avx2 where avx2_enabled().
std::size_t count_lines(const char *first, const char *last) {
#if defined(__x86_64__)
  if (avx2_enabled())
    return count_lines_avx2(first, last);
#endif
  return count_lines_portable(first, last);
}

// Reads the n atom lines, block by block as the line reader holds them (a mapped file: all at once).
// A block is split on `threads` threads at line starts. Thread k > 0 first counts the lines of part
// k - 1, so that it knows the row of its first line from those counts, while thread 0 already parses.
void read_atoms(LineReader &lines, const Layout &layout, std::size_t n, Frame &frame, unsigned threads,
                std::array<UninitialisedVector<int>, 3> &image) {
  const auto reserve = [&](std::size_t size) {
    frame.resize(size);
    frame.type.resize(layout.has_type ? size : 0);
    for (int d = 0; d < 3; ++d)
      image[d].resize(layout.image_column[d] ? size : 0);
  };
  const std::size_t ncolumns = layout.columns.size();
  // The fields of a line, pointing into the storage of the current size.
  const auto fields = [&] {
    std::vector<Field> result;
    for (std::size_t c = 0; c < ncolumns; ++c) {
      Field f;
      f.column = c;
      f.name = layout.names[c];
      switch (layout.columns[c]) {
      case Column::Skip:
        if (!result.empty() && result.back().kind == Field::Skip) {
          ++result.back().count;
          continue;
        }
        break;
      case Column::Id:
        f.kind = Field::Id;
        f.id = frame.id.data();
        break;
      case Column::Type:
        f.kind = Field::Int;
        f.integer = frame.type.data();
        break;
      case Column::X:
      case Column::Xu:
      case Column::Xs:
      case Column::Xsu:
        f.kind = Field::Real;
        f.real = frame.x.data();
        break;
      case Column::Y:
      case Column::Yu:
      case Column::Ys:
      case Column::Ysu:
        f.kind = Field::Real;
        f.real = frame.y.data();
        break;
      case Column::Z:
      case Column::Zu:
      case Column::Zs:
      case Column::Zsu:
        f.kind = Field::Real;
        f.real = frame.z.data();
        break;
      case Column::Ix:
      case Column::Iy:
      case Column::Iz:
        f.kind = Field::Int;
        f.integer = image[static_cast<int>(layout.columns[c]) - static_cast<int>(Column::Ix)].data();
        break;
      case Column::Radius:
      case Column::Diameter:
        f.kind = Field::Positive;
        f.real = frame.radius.data();
        break;
      }
      result.push_back(f);
    }
    return result;
  };
  reserve(std::min(frame.size(), n)); // the storage of the last frame, without zeroing it again

  constexpr std::size_t kLinesPerThread = 4096;
  for (std::size_t i = 0; i < n;) {
    const std::string_view text = lines.buffered_lines();
    if (text.empty())
      lines.fail("unexpected end of file: ITEM: ATOMS announced " + std::to_string(n) + " atoms, found " +
                     std::to_string(i),
                 "");
    // Storage for the lines the text can hold: a good atom line takes at least 2 bytes per column, and
    // the first shorter one stops the parse. So a bogus atom count cannot exhaust memory.
    const std::size_t rows = std::min(n - i, text.size() / (2 * ncolumns) + 1);
    if (i + rows > frame.size())
      reserve(std::min(n, std::max(i + rows, 2 * frame.size())));
    const AtomLineParser parser(lines, n, ncolumns, fields());
    const std::size_t first_number = lines.line_number() + 1;
    // Parts that take about equally long, estimated from the length of the first line; the last one
    // takes the rest of the text. Thread k > 0 first counts the lines of part k - 1, which takes about
    // kCountCost of the time of parsing them, so its part is smaller (measured with the AVX2 count, 10^6
    // atoms, 2 threads: best at 0.15 of 0.1-0.3 for the benchmark series in lattice and in random order).
    constexpr double kCountCost = 0.15;
    const char *const first = text.data(), *const last = first + text.size();
    const auto line_length = static_cast<std::size_t>(std::find(first, last, '\n') - first) + 1;
    const std::size_t estimate = std::min(text.size(), rows * line_length);
    const std::size_t parts = std::clamp<std::size_t>(rows / kLinesPerThread, 1, threads);
    std::vector<double> end_share(parts, 1); // the end of part k as a share of the text
    for (std::size_t k = 1; k < parts; ++k)
      end_share[k] = end_share[k - 1] + 1 - kCountCost * (end_share[k - 1] - (k > 1 ? end_share[k - 2] : 0));
    std::vector<const char *> start(parts + 1, last);
    start[0] = first;
    for (std::size_t k = 1; k < parts; ++k) {
      const auto offset =
          static_cast<std::size_t>(static_cast<double>(estimate) * end_share[k - 1] / end_share.back());
      start[k] = std::max(start[k - 1], std::find(first + offset, last, '\n') + 1);
    }
    std::vector<std::promise<std::size_t>> counted(parts - 1); // lines of part k, from thread k + 1
    std::vector<std::shared_future<std::size_t>> counts;
    for (auto &promise : counted)
      counts.push_back(promise.get_future().share());
    std::vector<std::size_t> parsed(parts, 0);
    std::vector<const char *> end(parts);
    // The first bad line wins: run_on_threads rethrows the error of the earliest part.
    run_on_threads(static_cast<unsigned>(parts), [&](unsigned part) {
      std::size_t before = 0; // lines of the earlier parts
      // Nothing before set_value may throw: the later parts wait for it.
      if (part > 0) {
        counted[part - 1].set_value(count_lines(start[part - 1], start[part]));
        for (std::size_t k = 0; k < part; ++k)
          before += counts[k].get();
      }
      end[part] = before < rows ? parser.parse(start[part], start[part + 1], rows - before, i + before,
                                               first_number + before, parsed[part])
                                : start[part];
    });
    std::size_t count = 0;
    const char *stop = first;
    for (std::size_t part = 0; part < parts; ++part)
      if (parsed[part] > 0) {
        count += parsed[part];
        stop = end[part];
      }
    lines.skip(static_cast<std::size_t>(stop - first), count);
    i += count;
  }
  if (layout.has_diameter)
    for (double &r : frame.radius)
      r *= 0.5;
  // Image flags move a particle by whole box edges, h i with LAMMPS' h = [[lx, xy, xz], [0, ly, yz],
  // [0, 0, lz]]; scaled positions s (fractions of the edges) become lo + h (s + i).
  if (layout.images() || layout.scaled) {
    const Box &b = *frame.box;
    const auto flag = [&](int d, std::size_t i) { return image[d].empty() ? 0.0 : double(image[d][i]); };
    const auto along_edges = [&](const double(&s)[3], double(&r)[3]) {
      r[0] = s[0] * b.length(0) + s[1] * b.xy + s[2] * b.xz;
      r[1] = s[1] * b.length(1) + s[2] * b.yz;
      r[2] = s[2] * b.length(2);
    };
    bool out_of_range = false; // a position beyond kLargestLength, which the values read were not
    for (std::size_t i = 0; i < n; ++i) {
      double *const position[3] = {&frame.x[i], &frame.y[i], &frame.z[i]};
      double shift[3], moved[3];
      for (int d = 0; d < 3; ++d)
        shift[d] = layout.scaled ? *position[d] + flag(d, i) : flag(d, i);
      along_edges(shift, moved);
      for (int d = 0; d < 3; ++d) {
        *position[d] = layout.scaled ? b.lo[d] + moved[d] : *position[d] + moved[d];
        out_of_range |= !length_in_range(*position[d]);
      }
    }
    for (std::size_t i = 0; i < n && out_of_range; ++i)
      if (!position_in_range(frame.x[i], frame.y[i], frame.z[i]))
        lines.fail_at(frame.first_line + i,
                      std::string(layout.scaled ? "position from the scaled columns"
                                                : "position unwrapped by the image flags") +
                          " is out of range (accepted: each coordinate " + kLengthRange + ")",
                      "(" + format_number(frame.x[i]) + ", " + format_number(frame.y[i]) + ", " +
                          format_number(frame.z[i]) + ")");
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
  // Blank lines and sections that are no part of a frame (LAMMPS writes ITEM: UNITS and ITEM: TIME
  // before ITEM: TIMESTEP) come before it.
  for (;;) {
    if (!lines_.next(line))
      return false;
    if (trim(line).empty())
      continue;
    if (!is_item(line))
      lines_.fail(atoms_announced_ < 0
                      ? "expected 'ITEM: TIMESTEP' at the start of a frame"
                      : "expected 'ITEM: TIMESTEP' at the start of a frame, after the " +
                            std::to_string(atoms_announced_) + " atom lines that the frame before announced",
                  line);
    // Lines ending in '\r' alone (old Mac text) are one line to the reader, which would skip it all as
    // an unknown section.
    if (line.find('\r') != std::string_view::npos)
      lines_.fail(kCarriageReturnInside, line);
    const Section section = section_of(line);
    if (section.name == "TIMESTEP" && section.rest.empty())
      break;
    if (is_frame_section(section))
      lines_.fail("expected 'ITEM: TIMESTEP' at the start of a frame", line);
    skip_section(lines_);
  }
  frame.source = lines_.name();
  frame.step = read_integer_line(lines_, "TIMESTEP");
  frame.step_line = lines_.line_number();
  frame.box.reset();
  std::int64_t natoms = -1;
  while (lines_.next(line)) {
    if (!is_item(line))
      lines_.fail("expected an 'ITEM:' line", line);
    const Section section = section_of(line);
    if (section.name == "TIMESTEP")
      lines_.fail("ITEM: TIMESTEP before the ITEM: ATOMS of the previous frame", line);
    if ((section.name == "NUMBER OF ATOMS" && natoms >= 0) || (section.name == "BOX BOUNDS" && frame.box))
      lines_.fail("a second ITEM: " + section.name + " in the frame", line);
    if (section.name == "NUMBER OF ATOMS" && section.rest.empty()) {
      natoms = read_integer_line(lines_, "NUMBER OF ATOMS");
    } else if (section.name == "BOX BOUNDS") {
      frame.box = read_box(lines_, section.rest);
    } else if (section.name == "ATOMS") {
      if (natoms < 0)
        lines_.fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS", line);
      const Layout layout =
          make_layout(section.rest, lines_, line, frame.box ? &*frame.box : nullptr, read_types_);
      frame.first_line = lines_.line_number() + 1;
      read_atoms(lines_, layout, static_cast<std::size_t>(natoms), frame, threads_, image_);
      atoms_announced_ = natoms;
      return true;
    } else {
      skip_section(lines_);
    }
  }
  lines_.fail("unexpected end of file before ITEM: ATOMS", "");
}

} // namespace sinter
