// The dump text reader: column mapping, unwrapping, gzip, skipped sections, and every error message.
#include "dump_text.h"
#include "line_reader.h"
#include "parse_number.h"
#include "series.h"
#include "synthetic.h"
#include "test_util.h"
#include "token_index.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include <zlib.h>

namespace sinter::test {
namespace {

const char *const kSmall = "ITEM: TIMESTEP\n"
                           "100\n"
                           "ITEM: NUMBER OF ATOMS\n"
                           "2\n"
                           "ITEM: BOX BOUNDS ff ff ff\n"
                           "0 10\n"
                           "0 10\n"
                           "0 10\n"
                           "ITEM: ATOMS id type x y z radius\n"
                           "7 1 1.5 2.5 3.5 0.5\n"
                           "3 2 4 5 6 0.25\n";

TEST(ParseNumber, AgreesWithStrtodOnLiggghtsAndRoundTripFormats) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mantissa(-10, 10);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const char *const formats[] = {"%g", "%.6g", "%.10g", "%.15g", "%.17g", "%.3e", "%.12f"};
  for (int k = 0; k < 20000; ++k) {
    char text[64];
    std::snprintf(text, sizeof text, formats[k % 7], mantissa(rng) * std::pow(10.0, exponent(rng)));
    double value = 0;
    ASSERT_TRUE(parse_double(text, value)) << text;
    EXPECT_EQ(value, std::strtod(text, nullptr)) << text; // bit-exact
  }
}

// Edge cases of the exact fast path (mantissa up to 2^53, |exponent| <= 22) and of the fallback.
const char *const kEdgeNumbers[] = {"0",
                                    "-0",
                                    "0.0",
                                    "-0.0",
                                    "0e0",
                                    "-0e-5",
                                    "1",
                                    "-1",
                                    "+1",
                                    "1.23456e-05",
                                    "-9.87975e-05",
                                    "1e-05",
                                    "1e+05",
                                    "9.90291e-05",
                                    "0.000970918",
                                    "-0.000970918",
                                    "1000000",
                                    "123456",
                                    "1e22",
                                    "1e23",
                                    "1e-22",
                                    "1e-23",
                                    "9007199254740992",
                                    "9007199254740993",
                                    "9007199254740991e-22",
                                    "9007199254740993e-22",
                                    "4503599627370497.5",
                                    "0.1",
                                    "0.2",
                                    "0.3",
                                    "2.2250738585072014e-308",
                                    "2.2250738585072011e-308",
                                    "4.9406564584124654e-324",
                                    "2.4703282292062328e-324",
                                    "1.7976931348623157e308",
                                    "1e-320",
                                    "1.0000000000000002",
                                    "0.30000000000000004",
                                    "123456789012345678",
                                    "1234567890123456789012",
                                    "0.1000000000000000055511151231257827",
                                    "00000000000000000000000000012.5",
                                    "0.00000000000000000000000000000000000001",
                                    "1e300",
                                    "1e-300",
                                    "5e-324",
                                    "3.141592653589793238462643383279",
                                    "6.02214076e23",
                                    "1.602176634e-19",
                                    "7.",
                                    ".7",
                                    "-.7e-3",
                                    "1E5"};

TEST(ParseNumber, EdgeCasesAgreeWithStrtod) {
  for (const char *text : kEdgeNumbers) {
    double value = 1;
    ASSERT_TRUE(parse_double(text, value)) << text;
    EXPECT_EQ(std::signbit(value), std::signbit(std::strtod(text, nullptr))) << text;
    EXPECT_EQ(value, std::strtod(text, nullptr)) << text;
  }
}

TEST(ParseNumber, RandomDigitsAndExponentsAgreeWithStrtod) {
  // Random digit strings (1-25 digits, a point anywhere or nowhere, leading zeros) with exponents that
  // cover the fast path and the whole range of double.
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> length(1, 25), digit(0, 9), exponent(-340, 320), small(-25, 25),
      coin(0, 3);
  for (int k = 0; k < 200000; ++k) {
    std::string text = coin(rng) == 0 ? "-" : "";
    const int n = length(rng);
    const int point = std::uniform_int_distribution<int>(0, n + 1)(rng);
    for (int d = 0; d < n; ++d) {
      if (d == point)
        text += '.';
      text += static_cast<char>('0' + digit(rng));
    }
    if (coin(rng) > 0)
      text += "e" + std::to_string(coin(rng) == 1 ? exponent(rng) : small(rng));
    errno = 0;
    const double expected = std::strtod(text.c_str(), nullptr);
    double value = 0;
    const bool accepted = parse_double(text, value);
    if (errno == ERANGE && std::isinf(expected)) { // overflow: rejected
      EXPECT_FALSE(accepted) << text;
      continue;
    }
    // Underflow too (strtod's ERANGE for subnormals and for zero) gives strtod's value.
    ASSERT_TRUE(accepted) << text;
    EXPECT_EQ(value, expected) << text;
    EXPECT_EQ(std::signbit(value), std::signbit(expected)) << text;
  }
}

TEST(TextReader, ReadsNumbersBitExactInEveryFieldPosition) {
  // The atom parser scans numbers in place, followed by a blank, a newline or "\r\n": the same values as
  // strtod, for coordinates of magnitude up to 1e50; those beyond are refused. The input ending inside the
  // last line (no newline after it) is a file cut short, however complete that line looks.
  std::vector<const char *> numbers;
  for (const char *number : kEdgeNumbers)
    if (std::fabs(std::strtod(number, nullptr)) <= 1e50)
      numbers.push_back(number);
  ASSERT_EQ(numbers.size(), std::size(kEdgeNumbers) - 2); // 1.7976931348623157e308 and 1e300
  std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(numbers.size()) +
                     "\nITEM: ATOMS id x y z radius\n";
  std::size_t id = 0;
  for (const char *number : numbers) {
    ++id;
    text +=
        std::to_string(id) + "\t" + number + " " + number + "  " + number + " 1" + (id % 2 ? "\n" : "\r\n");
  }
  const Frame f = read_text(text).at(0);
  const std::string last_line =
      std::to_string(id) + "\t" + numbers.back() + " " + numbers.back() + "  " + numbers.back() + " 1";
  ASSERT_EQ(id % 2, 1u);
  EXPECT_EQ(error_of([&] { read_text(text.substr(0, text.size() - 1)); }),
            "mem:" + std::to_string(id + 5) +
                ": the file ends inside this line, which has no newline: cut short (if the file is complete, "
                "end it with a newline): '" +
                last_line + "'");
  for (std::size_t k = 0; k < numbers.size(); ++k) {
    const double expected = std::strtod(numbers[k], nullptr);
    EXPECT_EQ(f.x[k], expected) << numbers[k];
    EXPECT_EQ(f.z[k], expected) << numbers[k];
    EXPECT_EQ(std::signbit(f.y[k]), std::signbit(expected)) << numbers[k];
  }
  const std::string head =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z radius\n1 1e50 -1e50 0 ";
  EXPECT_EQ(read_text(head + "1e-50\n2 0 0 0 1e50\n").at(0).x[0], 1e50);
  EXPECT_EQ(error_of([&] { read_text(head + "1\n2 0 -1.0000001e50 0 1\n"); }),
            "mem:7: bad value '-1.0000001e50' in column 3 (y; accepted: a number from -1e50 to 1e50): '2 0 "
            "-1.0000001e50 0 1'");
  EXPECT_EQ(error_of([&] { read_text(head + "9.9e-51\n2 0 0 0 1\n"); }),
            "mem:6: bad value '9.9e-51' in column 5 (radius; accepted: a number from 1e-50 to 1e50): '1 1e50 "
            "-1e50 0 "
            "9.9e-51'");
}

TEST(TextReader, ReadsRepeatedRadiusTextAsTheValueOfThatText) {
  // The radius column takes the value of the line above when its text is the same: runs of equal texts,
  // texts that share a prefix, texts of 8 bytes and more, radius inside the line and at its end, diameter.
  const char *const radii[] = {
      "1e-05", "1e-05",    "1e-05",    "2e-05",     "1e-041",     "1e-041",     "0.5",     "0.55",    "0.5",
      "0.5",   "5",        "5",        "0.0000125", "0.0000125",  "1e-05",      "1.5e-05", "1.5e-05", "1e-5",
      "1e-05", "12345678", "12345678", "1e-05",     "0.00001234", "0.00001234", "1e-05"};
  const std::size_t n = std::size(radii);
  const std::string head =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(n) + "\nITEM: ATOMS ";
  std::string inside = head + "id radius x y z\n", last = head + "id x y z radius\n",
              diameter = head + "id x y z diameter\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::string id = std::to_string(k + 1);
    inside += id + " " + radii[k] + " 0 0 0\n";
    last += id + " 0 0 0 " + radii[k] + "\n";
    diameter += id + " 0 0 0 " + radii[k] + "\n";
  }
  const Frame a = read_text(inside).at(0), b = read_text(last).at(0), c = read_text(diameter).at(0);
  for (std::size_t k = 0; k < n; ++k) {
    const double expected = std::strtod(radii[k], nullptr);
    EXPECT_EQ(a.radius[k], expected) << k << ": " << radii[k];
    EXPECT_EQ(b.radius[k], expected) << k << ": " << radii[k];
    EXPECT_EQ(c.radius[k], expected / 2) << k << ": " << radii[k];
  }
  // The separator is part of the text compared: after "0.5 ", "0.5\v" is a bad value.
  const std::string vertical_tab =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id radius x y z\n"
      "1 0.5 0 0 0\n2 0.5\v 0 0 0\n";
  EXPECT_EQ(error_of([&] { read_text(vertical_tab); }),
            "mem:7: bad value '0.5\\x0b' in column 2 (radius; accepted: a number from 1e-50 to 1e50): '2 "
            "0.5\\x0b 0 0 0'");
  // A bad text after a run of good ones is still read, and reported.
  std::string bad = head + "id x y z radius\n";
  for (std::size_t k = 1; k < n; ++k)
    bad += std::to_string(k) + " 0 0 0 1e-05\n";
  bad += std::to_string(n) + " 0 0 0 1e-05x\n";
  EXPECT_EQ(error_of([&] { read_text(bad); }),
            "mem:" + std::to_string(n + 5) +
                ": bad value '1e-05x' in column 5 (radius; accepted: a number from 1e-50 to 1e50): '" +
                std::to_string(n) + " 0 0 0 1e-05x'");
}

TEST(ParseNumber, IntegersAgreeWithFromChars) {
  std::vector<std::string> texts = {"0",
                                    "-0",
                                    "007",
                                    "-",
                                    "+1",
                                    "",
                                    " 1",
                                    "1 ",
                                    "1e5",
                                    "1.0",
                                    "--1",
                                    "2147483647",
                                    "2147483648",
                                    "-2147483648",
                                    "-2147483649",
                                    "9223372036854775807",
                                    "9223372036854775808",
                                    "-9223372036854775808",
                                    "-9223372036854775809",
                                    "99999999999999999999",
                                    "000000000000000000000000000000000001",
                                    "-0000000000000000000009223372036854775808"};
  std::mt19937_64 rng(13);
  for (int k = 0; k < 20000; ++k)
    texts.push_back(std::to_string(static_cast<std::int64_t>(rng()) >> (k % 64)));
  for (const std::string &text : texts) {
    const char *end = text.data() + text.size();
    std::int64_t wide = 0, wide_expected = 0;
    const auto [wide_ptr, wide_ec] = std::from_chars(text.data(), end, wide_expected);
    ASSERT_EQ(parse_integer(text, wide), wide_ec == std::errc() && wide_ptr == end && !text.empty()) << text;
    if (parse_integer(text, wide)) {
      EXPECT_EQ(wide, wide_expected) << text;
    }
    int narrow = 0, narrow_expected = 0;
    const auto [narrow_ptr, narrow_ec] = std::from_chars(text.data(), end, narrow_expected);
    ASSERT_EQ(parse_integer(text, narrow), narrow_ec == std::errc() && narrow_ptr == end && !text.empty())
        << text;
    if (parse_integer(text, narrow)) {
      EXPECT_EQ(narrow, narrow_expected) << text;
    }
  }
}

TEST(ParseNumber, AcceptsPlainForms) {
  double v = 0;
  for (const auto &[text, expected] :
       std::vector<std::pair<std::string, double>>{{"1", 1},
                                                   {"-2.5", -2.5},
                                                   {"+3", 3},
                                                   {".5", 0.5},
                                                   {"5.", 5},
                                                   {"1e-05", 1e-5},
                                                   {"2E+3", 2000},
                                                   {"0.000123456789012345678901", 0.000123456789012345678901},
                                                   {"12345678901234567890123", 1.2345678901234568e22}}) {
    ASSERT_TRUE(parse_double(text, v)) << text;
    EXPECT_EQ(v, expected) << text;
  }
}

TEST(ParseNumber, NumbersBelowTheSmallestSubnormalAreSignedZeros) {
  // strtod's rounding: below 2^-1075 a number is zero, with its sign; the text's digits and exponent
  // both count ("0.001e-322" is 1e-325).
  for (const char *text :
       {"1e-400", "-2.5e-330", "0.001e-322", "000.0000e-99999999", "2e-324", "-1e-100000"}) {
    double value = 1;
    ASSERT_TRUE(parse_double(text, value)) << text;
    EXPECT_EQ(value, 0.0) << text;
    EXPECT_EQ(std::signbit(value), text[0] == '-') << text;
  }
  double value = 0;
  ASSERT_TRUE(parse_double("5e-324", value));
  EXPECT_EQ(value, std::strtod("5e-324", nullptr));
  EXPECT_FALSE(parse_double("1000e306", value)); // 1e309: overflow, though its exponent is below 308
  EXPECT_FALSE(parse_double("-0.1e310", value));
}

TEST(ParseNumber, RejectsNonNumbers) {
  double v = 0;
  for (const char *text :
       {"", "-", ".", "e5", "1e", "1e+", "1.2.3", "1,5", "nan", "inf", "0x10", "1e999", "12a", " 1"})
    EXPECT_FALSE(parse_double(text, v)) << text;
}

TEST(TextReader, ReadsOneFrameByColumnNames) {
  const auto frames = read_text(kSmall);
  ASSERT_EQ(frames.size(), 1u);
  const Frame &f = frames[0];
  EXPECT_EQ(f.step, 100);
  EXPECT_EQ(f.source, "mem");
  EXPECT_EQ(plain(f.id), (std::vector<std::int64_t>{7, 3}));
  EXPECT_EQ(plain(f.type), (std::vector<int>{1, 2}));
  EXPECT_EQ(plain(f.x), (std::vector<double>{1.5, 4}));
  EXPECT_EQ(plain(f.y), (std::vector<double>{2.5, 5}));
  EXPECT_EQ(plain(f.z), (std::vector<double>{3.5, 6}));
  EXPECT_EQ(plain(f.radius), (std::vector<double>{0.5, 0.25}));
  ASSERT_TRUE(f.box.has_value());
  EXPECT_FALSE(f.box->any_periodic());
  EXPECT_EQ(f.box->volume(), 1000);
  EXPECT_TRUE(f.unwrapped);
}

TEST(TextReader, ShuffledColumnsUnknownColumnsAndDiameterGiveTheSameFrames) {
  Frame f = lattice_frame(64, 2, 1, 3);
  f.step = 5;
  const auto reference = read_text(dump_text({f}, {"id", "type", "x", "y", "z", "radius"}));
  const auto shuffled =
      read_text(dump_text({f}, {"vx", "z", "diameter", "c_contacts", "y", "id", "fz", "x", "type"}));
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(shuffled.size(), 1u);
  expect_same_particles(reference[0], shuffled[0], 0);
  expect_same_particles(reference[0], f, 0);
}

TEST(TextReader, UnwrapsWithImageFlagsInPeriodicBoxes) {
  Frame f = lattice_frame(27, 2, 1, 4);
  Box &box = *f.box;
  box.periodic = {true, true, false};
  box.lo = {-2, -2, -4};
  box.hi = {2, 2, 4}; // particles stick out along x and y: wrapped and flagged in the dump
  const auto flagged = read_text(dump_text({f}, {"id", "x", "y", "z", "ix", "iy", "iz", "radius"}));
  const auto unwrapped = read_text(dump_text({f}, {"id", "xu", "yu", "zu", "radius"}));
  const auto wrapped = read_text(dump_text({f}, {"id", "x", "y", "z", "radius"}));
  expect_same_particles(flagged[0], f, 1e-14);
  expect_same_particles(unwrapped[0], f, 0);
  EXPECT_TRUE(flagged[0].unwrapped);
  EXPECT_TRUE(unwrapped[0].unwrapped);
  EXPECT_FALSE(wrapped[0].unwrapped);
  int outside = 0;
  for (double x : f.x)
    outside += x < -2 || x >= 2;
  EXPECT_GT(outside, 0); // the test really exercised the image flags
}

TEST(TextReader, ReadsScaledPositionsWithAndWithoutImageFlags) {
  // xs ys zs (wrapped, with image flags along the periodic axes) and xsu ysu zsu: lo + s * L.
  Frame f = lattice_frame(27, 2, 1, 4);
  Box &box = *f.box;
  box.periodic = {true, false, true};
  box.lo = {-2, -3, -4};
  box.hi = {2, 5, 3};
  const auto scaled = read_text(dump_text({f}, {"id", "xs", "ys", "zs", "ix", "iy", "iz", "radius"}));
  const auto unwrapped = read_text(dump_text({f}, {"id", "xsu", "ysu", "zsu", "radius"}));
  const auto wrapped = read_text(dump_text({f}, {"id", "xs", "ys", "zs", "radius"}));
  expect_same_particles(scaled[0], f, 1e-13);
  expect_same_particles(unwrapped[0], f, 1e-13);
  EXPECT_TRUE(scaled[0].unwrapped);
  EXPECT_TRUE(unwrapped[0].unwrapped);
  EXPECT_FALSE(wrapped[0].unwrapped);
  // Of two complete kinds the one unwrapped along more axes wins, the unscaled one on a tie; a stray
  // column of the other kind does not count. (The last two found by a review.)
  expect_same_particles(read_text(dump_text({f}, {"id", "xs", "xu", "ys", "yu", "zsu", "zu", "radius"}))[0],
                        f, 0);
  const Frame both = read_text(dump_text({f}, {"id", "x", "y", "z", "xsu", "ysu", "zsu", "radius"}))[0];
  expect_same_particles(both, f, 1e-13);
  EXPECT_TRUE(both.unwrapped);
  expect_same_particles(
      read_text(dump_text({f}, {"id", "xu", "xs", "ys", "zs", "ix", "iy", "iz", "radius"}))[0], f, 1e-13);
  int outside = 0;
  for (double x : f.x)
    outside += x < -2 || x >= 2;
  EXPECT_GT(outside, 0); // the test really exercised the image flags
}

TEST(TextReader, PositionsOfTwoKindsUnwrappedAlongAsManyAxesAreTheUnscaledOnes) {
  // The two kinds disagree: unscaled (1, 2, 3) with image flags (1, 0, 0), scaled 0.5 of the edges 10.
  // An axis counts as unwrapped by its u column, by image flags, or by not being periodic (found by an
  // independent check: x + ix lost to xsu in a periodic box, x to xsu in a free one).
  const auto position = [](const std::string &flags, const std::string &columns, const std::string &values) {
    const Frame f =
        read_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS " + flags +
                  "\n0 10\n0 10\n0 10\nITEM: ATOMS id " + columns + " radius\n1 " + values + " 0.5\n")
            .at(0);
    return std::array<double, 3>{f.x[0], f.y[0], f.z[0]};
  };
  using P = std::array<double, 3>;
  const std::string both = "x y z ix iy iz xsu ysu zsu", values = "1 2 3 1 0 0 0.5 0.5 0.5";
  EXPECT_EQ(position("pp pp pp", both, values), (P{11, 2, 3})); // 3 axes each: a tie
  EXPECT_EQ(position("ff ff ff", "x y z xsu ysu zsu", "1 2 3 0.5 0.5 0.5"), (P{1, 2, 3}));
  EXPECT_EQ(position("pp ff ff", "x y z ix xsu ysu zsu", "1 2 3 1 0.5 0.5 0.5"), (P{11, 2, 3}));
  EXPECT_EQ(position("pp ff ff", "x y z xsu ysu zsu", "1 2 3 0.5 0.5 0.5"), (P{5, 5, 5})); // 2 axes to 3
  EXPECT_EQ(position("pp pp pp", "x y z xsu ysu zsu", "1 2 3 0.5 0.5 0.5"), (P{5, 5, 5})); // 0 to 3
  EXPECT_EQ(position("pp pp pp", "xs ys zs ix iy iz xu yu zu", "0.5 0.5 0.5 1 0 0 1 2 3"), (P{1, 2, 3}));
}

TEST(TextReader, PositionsMovedOutOfRangeByImageFlagsOrScaledColumnsNameTheirLine) {
  // Values in range (a box edge of 1e50, image flag 2 or a scaled 2) that make a position beyond 1e50.
  const std::string head =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1e50\n0 "
      "1\n0 1\nITEM: ATOMS id ";
  EXPECT_EQ(error_of([&] { read_text(head + "x y z ix radius\n1 1 0.5 0.5 0 1\n2 1 0.5 0.5 2 1\n"); }),
            "mem:11: position unwrapped by the image flags is out of range (accepted: each coordinate a "
            "number from "
            "-1e50 to 1e50): '(2e+50, 0.5, 0.5)'");
  EXPECT_EQ(error_of([&] { read_text(head + "xsu ysu zsu radius\n1 2 0.5 0.5 1\n2 0.5 0.5 0.5 1\n"); }),
            "mem:10: position from the scaled columns is out of range (accepted: each coordinate a number "
            "from -1e50 "
            "to 1e50): '(2e+50, 0.5, 0.5)'");
  EXPECT_EQ(read_text(head + "x y z ix radius\n1 1 0.5 0.5 0 1\n2 1 0.5 0.5 -1 1\n").at(0).x[1], 1 - 1e50);
}

TEST(TextReader, ReadsScaledPositionsInTriclinicBoxes) {
  // The box of UnwrapsTriclinicBoxesWithTilt (lo 0, edges 10, xy = 1, xz = -1, yz = 0.5).
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                           "ITEM: BOX BOUNDS xy xz yz pp pp pp\n-1 11 1\n0 10.5 -1\n0 10 0.5\n";
  const Frame f =
      read_text(head + "ITEM: ATOMS id xs ys zs ix iy iz radius\n1 0.1 0.2 0.3 1 2 3 0.5\n").at(0);
  // s + i = (1.1, 2.2, 3.3): x = lx sx + xy sy + xz sz, y = ly sy + yz sz, z = lz sz
  EXPECT_DOUBLE_EQ(f.x[0], 11 + 2.2 - 3.3);
  EXPECT_DOUBLE_EQ(f.y[0], 22 + 1.65);
  EXPECT_DOUBLE_EQ(f.z[0], 33);
  const Frame u = read_text(head + "ITEM: ATOMS id xsu ysu zsu radius\n1 1.1 2.2 3.3 0.5\n").at(0);
  EXPECT_DOUBLE_EQ(u.x[0], f.x[0]);
  EXPECT_DOUBLE_EQ(u.y[0], f.y[0]);
  EXPECT_DOUBLE_EQ(u.z[0], f.z[0]);
}

TEST(TextReader, ReadsItemLinesWithTabsAndRunsOfBlanks) {
  // The same frame with its ITEM: lines spaced otherwise: the box (and so its periodicity, which makes the
  // box volume the default) is read, not skipped as an unknown section. (Found by adversarial testing.)
  const std::string plain =
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 "
      "10\nITEM: ATOMS id x y z radius\n1 1 2 3 0.5\n";
  std::string spaced = plain;
  for (const auto &[from, to] : {std::pair<std::string, std::string>{"ITEM: TIMESTEP", "ITEM:\tTIMESTEP"},
                                 {"NUMBER OF ATOMS", "NUMBER  OF\tATOMS "},
                                 {"BOX BOUNDS pp", "BOX\tBOUNDS  pp"},
                                 {"ITEM: ATOMS", "ITEM:  ATOMS\t"}})
    spaced.replace(spaced.find(from), from.size(), to);
  const Frame a = read_text(plain).at(0), b = read_text(spaced).at(0);
  ASSERT_TRUE(b.box.has_value());
  EXPECT_EQ(b.box->periodic, a.box->periodic);
  EXPECT_EQ(b.box->hi, a.box->hi);
  EXPECT_EQ(b.step, 5);
  expect_same_particles(a, b, 0);
}

TEST(TextReader, IgnoresImageFlagsAlongNonPeriodicAxes) {
  const Frame f =
      read_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff sm\n0 10\n0 10\n0 "
                "10\nITEM: ATOMS id x y z ix iy iz radius\n1 1 2 3 1 -1 2 0.5\n")
          .at(0);
  EXPECT_EQ(f.x[0], 11);
  EXPECT_EQ(f.y[0], 2);
  EXPECT_EQ(f.z[0], 3);
  EXPECT_TRUE(f.unwrapped);
}

TEST(TextReader, UnwrapsTriclinicBoxesWithTilt) {
  const std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                           "ITEM: BOX BOUNDS xy xz yz pp pp pp\n"
                           // bounds and tilts: xlo_bound = xlo + min(0, xy, xz, xy + xz) with xy = 1,
                           // xz = -1, yhi_bound = yhi + max(0, yz) with yz = 0.5 (LAMMPS convention)
                           "-1 11 1\n"
                           "0 10.5 -1\n"
                           "0 10 0.5\n"
                           "ITEM: ATOMS id x y z ix iy iz radius\n"
                           "1 1 2 3 1 2 3 0.5\n";
  const Frame f = read_text(text).at(0);
  const Box &b = *f.box;
  EXPECT_EQ(b.lo, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(b.hi, (std::array<double, 3>{10, 10, 10}));
  EXPECT_EQ(b.xy, 1);
  EXPECT_EQ(b.xz, -1);
  EXPECT_EQ(b.yz, 0.5);
  // x + ix*lx + iy*xy + iz*xz, y + iy*ly + iz*yz, z + iz*lz
  EXPECT_DOUBLE_EQ(f.x[0], 1 + 10 + 2 - 3);
  EXPECT_DOUBLE_EQ(f.y[0], 2 + 20 + 1.5);
  EXPECT_DOUBLE_EQ(f.z[0], 3 + 30);
  EXPECT_DOUBLE_EQ(b.volume(), 1000);
}

TEST(TextReader, SkipsUnknownSectionsAndReadsManyFramesAndOldBoxHeaders) {
  // Unknown sections inside a frame, before its ITEM: TIMESTEP (LAMMPS' dump_modify units yes and
  // time yes write them there) and after its atoms.
  const std::string text = "ITEM: UNITS\nlj\nITEM: TIME\n0\n" + std::string(kSmall) +
                           "ITEM: EXTRA\nsome text\n\nITEM: UNITS\nsi\nITEM: TIMESTEP\n200\nITEM: UNITS\nsi\n"
                           "ITEM: TIME\n0.5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS\n0 1\n0 1\n0 1\n"
                           "ITEM: ATOMS id xu yu zu diameter\r\n9 1 2 3 4\r\n\n\nITEM: TIME\n1\n";
  const auto frames = read_text(text);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].step, 100);
  EXPECT_EQ(frames[1].step, 200);
  EXPECT_EQ(plain(frames[1].id), (std::vector<std::int64_t>{9}));
  EXPECT_EQ(plain(frames[1].radius), (std::vector<double>{2}));
  EXPECT_TRUE(frames[1].type.empty());
  EXPECT_FALSE(frames[1].box->any_periodic());
  // An old triclinic header, without flags: the tilted cell's bounding box, nothing periodic.
  const Frame tilted =
      read_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz\n0 2.5 0.5\n"
                "0 1 0\n0 1 0\nITEM: ATOMS id x y z radius\n1 0.5 0.5 0.5 0.1\n")
          .at(0);
  EXPECT_FALSE(tilted.box->any_periodic());
  EXPECT_EQ(tilted.box->xy, 0.5);
  EXPECT_EQ(tilted.box->hi[0], 2);
}

TEST(TextReader, ReadsGzipAndPlainFilesAlike) {
  const auto dir = scratch_dir();
  Frame f = lattice_frame(125, 2, 1, 6);
  const std::string text =
      dump_text({f, shrunk(f, 0.9, f.box->lo.data(), 10)}, {"id", "x", "y", "z", "radius"});
  write_file(dir / "a.dump", text);
  write_gzip(dir / "a.dump.gz", text);
  const auto plain = read_text_file(dir / "a.dump");
  const auto packed = read_text_file(dir / "a.dump.gz");
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(packed.size(), 2u);
  for (int k = 0; k < 2; ++k)
    expect_same_particles(plain[k], packed[k], 0);
  // One gzip member is inflated whole (the text in memory); two members (as `cat a.gz b.gz` makes) go
  // through zlib's stream, with the same frames.
  const auto inflated = open_file((dir / "a.dump.gz").string())->contents();
  ASSERT_TRUE(inflated.has_value());
  EXPECT_EQ(*inflated, text);
  const std::size_t half = text.find("ITEM: TIMESTEP", 1);
  write_gzip(dir / "first.gz", text.substr(0, half));
  write_gzip(dir / "second.gz", text.substr(half));
  write_file(dir / "two.dump.gz", read_file(dir / "first.gz") + read_file(dir / "second.gz"));
  EXPECT_FALSE(open_file((dir / "two.dump.gz").string())->contents().has_value());
  const auto members = read_text_file(dir / "two.dump.gz");
  ASSERT_EQ(members.size(), 2u);
  for (int k = 0; k < 2; ++k)
    expect_same_particles(plain[k], members[k], 0);
  // Bytes after the last member that start no member (text appended to the compressed file) are an
  // error naming where the gzip data end, not passed over: after one member and after two.
  const std::string one_member = read_file(dir / "a.dump.gz");
  const std::string appended = "ITEM: TIMESTEP\n20\n";
  write_file(dir / "appended.dump.gz", one_member + appended);
  write_file(dir / "appended2.dump.gz", read_file(dir / "two.dump.gz") + appended);
  const std::string members_end = std::to_string(read_file(dir / "two.dump.gz").size());
  const std::string lines = std::to_string(std::count(text.begin(), text.end(), '\n') + 1);
  for (const auto &[name, end] : {std::pair{"appended.dump.gz", std::to_string(one_member.size())},
                                  std::pair{"appended2.dump.gz", members_end}})
    EXPECT_EQ(error_of([&] { read_text_file(dir / name); }),
              (dir / name).string() + ":" + lines + ": read error: the gzip data end at byte " + end +
                  " of the file, and the bytes after them are not gzip data (text appended to a "
                  "compressed file?): ''");
  // A second member cut short after its magic bytes is a stream cut short.
  write_file(dir / "magic.dump.gz", one_member + "\x1f\x8b");
  EXPECT_EQ(error_of([&] { read_text_file(dir / "magic.dump.gz"); }),
            (dir / "magic.dump.gz").string() + ":" + lines + ": read error: unexpected end of file: ''");
  // A wrong checksum: not inflated whole, and zlib's stream reports it.
  std::string corrupt = read_file(dir / "a.dump.gz");
  corrupt[corrupt.size() - 8] = static_cast<char>(corrupt[corrupt.size() - 8] ^ 1);
  write_file(dir / "crc.dump.gz", corrupt);
  EXPECT_FALSE(open_file((dir / "crc.dump.gz").string())->contents().has_value());
  EXPECT_EQ(error_of([&] { read_text_file(dir / "crc.dump.gz"); }),
            (dir / "crc.dump.gz").string() +
                ":1: corrupt compressed data (incorrect data check): the text is lost from this line on: ''");
}

TEST(TextReader, ReadsLinesLongerThanTheBufferAndHugeFramesInPieces) {
  // 200000 atoms (more than one buffer fill) with a long stand-in column list.
  Frame f = lattice_frame(200000, 2, 1, 8);
  std::vector<std::string> columns = {"id", "x", "y", "z", "radius"};
  const auto frames = read_text(dump_text({f}, columns));
  expect_same_particles(frames.at(0), f, 0);
  const std::string long_line = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius" +
                                std::string(5 << 20, ' ') + "\n1 0 0 0 1\n";
  EXPECT_EQ(read_text(long_line).at(0).radius[0], 1);
}

TEST(TextReader, ParallelParsingGivesTheSameFramesAndTheFirstBadLine) {
  Frame f = lattice_frame(100000, 2, 1, 8);
  f.step = 3;
  std::string text = dump_text({f, f}, {"id", "type", "x", "y", "z", "ix", "iy", "iz", "radius"});
  for (const bool streamed : {false, true})
    for (unsigned threads : {1u, 2u, 3u}) {
      TextDumpReader reader(memory_source(text, streamed), "mem", threads);
      Frame g;
      for (int k = 0; k < 2; ++k) {
        ASSERT_TRUE(reader.next(g));
        expect_same_particles(g, f, 0);
      }
      EXPECT_FALSE(reader.next(g));
    }
  // Bad values at atoms 70000 and 90000 (lines 70010 and 90010): the first one is reported.
  const auto replace_line = [&](std::size_t number, const std::string &line) {
    std::size_t begin = 0;
    for (std::size_t k = 1; k < number; ++k)
      begin = text.find('\n', begin) + 1;
    text.replace(begin, text.find('\n', begin) - begin, line);
  };
  replace_line(90010, "1 1 0 0 0 0 0 0 bad");
  replace_line(70010, "1 1 0 0 0 0 0 0 -2");
  // The same error with every split and both ways of reading.
  const auto expect_error = [&](const std::string &message) {
    for (const bool streamed : {false, true})
      for (unsigned threads : {1u, 2u, 3u})
        EXPECT_EQ(error_of([&] {
                    TextDumpReader reader(memory_source(text, streamed), "mem", threads);
                    Frame g;
                    reader.next(g);
                  }),
                  message)
            << threads << " threads, streamed " << streamed;
  };
  expect_error("mem:70010: bad value '-2' in column 9 (radius; accepted: a number from 1e-50 to 1e50): '1 1 "
               "0 0 0 0 0 0 -2'");
  // One more in the first part of every split: it wins over the later parts.
  replace_line(20010, "1 1 0 0 0 0 0 0 1 1");
  expect_error("mem:20010: more than 9 columns: '1 1 0 0 0 0 0 0 1 1'");
}

TEST(TextReader, SplitsFramesWhoseFirstAtomLineIsFarLongerOrShorterThanTheRest) {
  // The parts of the threads are estimated from the first atom line: far too long (then the parts after
  // the frame's end read nothing) or far too short (the last part reads the rest).
  Frame f = lattice_frame(50000, 2, 1, 8);
  const std::vector<std::string> columns = {"id", "type", "x", "y", "z", "radius"};
  const std::string plain = dump_text({f}, columns);
  const std::size_t first_atom = plain.find('\n', plain.find("ITEM: ATOMS")) + 1;
  const std::size_t first_end = plain.find('\n', first_atom);
  std::string long_first = plain, short_rest = plain.substr(0, first_end);
  long_first.insert(first_end, std::string(20000, ' '));
  for (std::size_t at = first_end; at != std::string::npos;) { // later lines end in 40 tabs
    const std::size_t next = plain.find('\n', at + 1);
    short_rest += plain.substr(at, next == std::string::npos ? std::string::npos : next - at);
    if (next != std::string::npos)
      short_rest += std::string(40, '\t');
    at = next;
  }
  for (const std::string *text : {&long_first, &short_rest})
    for (unsigned threads : {2u, 3u}) {
      const std::string two_frames = *text + *text; // outlives the reader's view of it
      TextDumpReader reader(memory_source(two_frames), "mem", threads);
      Frame g;
      for (int k = 0; k < 2; ++k) {
        ASSERT_TRUE(reader.next(g));
        expect_same_particles(g, f, 0);
      }
      EXPECT_FALSE(reader.next(g));
    }
}

TEST(TokenIndex, FindsTheFieldsAndLinesOfAByteByByteScan) {
  // Random text of blanks, tabs, newlines, carriage returns, NULs, other control and field bytes, at every
  // alignment and length up to a block: index_tokens (AVX2 where the processor has it) and the portable
  // kernel agree with a plain scan.
  std::mt19937_64 rng(3);
  // (with the bytes next to ' ' and the high ones, for the word-wise comparisons of the portable kernel)
  const char alphabet[] = {' ',    ' ',    '\t',   '\n', '\r', '\0', '\x1f', '!',
                           '\x7f', '\xc3', '\xff', 'a',  '1',  '.',  '-',    'e'};
  std::uniform_int_distribution<std::size_t> pick(0, sizeof alphabet - 1), length(0, 3000);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t n = trial == 0 ? TokenIndex::kMaxBlock : length(rng);
    std::string text(n + 64, 'x');
    const std::size_t offset = trial % 64;
    for (std::size_t k = 0; k < n; ++k)
      text[offset + k] = alphabet[pick(rng)];
    const char *block = text.data() + offset;
    std::vector<std::uint32_t> starts, ends;
    bool carriage_return = false;
    const auto separator = [](char c) { return c == ' ' || c == '\t' || c == '\n'; };
    for (std::size_t k = 0; k < n; ++k) {
      if (!separator(block[k]) && (k == 0 || separator(block[k - 1])))
        starts.push_back(static_cast<std::uint32_t>(k));
      if (block[k] == '\n')
        ends.push_back(static_cast<std::uint32_t>(k));
      carriage_return = carriage_return || block[k] == '\r';
    }
    TokenIndex fast, portable;
    index_tokens(block, n, fast);
    index_tokens_portable(block, n, portable);
    for (const TokenIndex *index : {&fast, &portable}) {
      ASSERT_EQ(index->fields, starts.size()) << trial;
      ASSERT_EQ(index->lines, ends.size()) << trial;
      EXPECT_TRUE(std::equal(starts.begin(), starts.end(), index->field_starts.begin())) << trial;
      EXPECT_TRUE(std::equal(ends.begin(), ends.end(), index->line_ends.begin())) << trial;
      EXPECT_EQ(index->carriage_return, carriage_return) << trial;
    }
  }
}

TEST(TextReader, ReadsBlocksWithTabsRunsOfBlanksAndCarriageReturnsLikeSimpleLines) {
  // 5000 atoms (several blocks of the block-wise parser) whose lines are split by runs of blanks and
  // tabs, start or end with blanks, and in one stretch end in "\r\n"; a skipped column comes first.
  const Frame f = lattice_frame(5000, 2, 1, 8);
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> blanks(1, 3), coin(0, 3);
  const auto gap = [&] {
    std::string g;
    for (int k = blanks(rng); k > 0; --k)
      g += coin(rng) == 0 ? '\t' : ' ';
    return g;
  };
  std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n5000\nITEM: ATOMS vx id x y z radius\n";
  char number[32];
  const auto format = [&](double v) {
    std::snprintf(number, sizeof number, "%.17g", v);
    return std::string(number);
  };
  for (std::size_t i = 0; i < f.size(); ++i) {
    text += (coin(rng) == 0 ? gap() : "") + "0.5" + gap() + std::to_string(f.id[i]) + gap() + format(f.x[i]) +
            gap() + format(f.y[i]) + gap() + format(f.z[i]) + gap() + format(f.radius[i]) +
            (coin(rng) == 0 ? gap() : "") + (i >= 2000 && i < 2300 ? "\r\n" : "\n");
  }
  expect_same_particles(read_text(text).at(0), f, 0);
  // A line longer than a block in the middle (it is read on its own).
  std::string long_line = text;
  const std::size_t line_3001 = [&] {
    std::size_t at = long_line.find("ITEM: ATOMS");
    for (int k = 0; k < 3001; ++k)
      at = long_line.find('\n', at) + 1;
    return at;
  }();
  long_line.insert(long_line.find(' ', line_3001 + 1), std::string(40000, ' '));
  expect_same_particles(read_text(long_line).at(0), f, 0);
  // An ITEM: line in place of an atom (here the skipped first column would not catch it).
  const std::size_t line_1001 = [&] {
    std::size_t at = text.find("ITEM: ATOMS");
    for (int k = 0; k < 1001; ++k)
      at = text.find('\n', at) + 1;
    return at;
  }();
  text.replace(line_1001, text.find('\n', line_1001) - line_1001, "ITEM: 1 2 3 4 5");
  EXPECT_EQ(error_of([&] { read_text(text); }),
            "mem:1006: ITEM: ATOMS announced 5000 atoms, found 1000: 'ITEM: 1 2 3 4 5'");
}

struct BadInput {
  const char *text;
  const char *message;
};

// Names the cases in test listings (and in ctest) after their message.
void PrintTo(const BadInput &input, std::ostream *out) {
  std::string name;
  for (const char *c = input.message; *c != '\0' && name.size() < 60; ++c)
    name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  *out << name;
}

class TextReaderErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(TextReaderErrors, NameFileLineProblemAndText) {
  EXPECT_EQ(error_of([&] { read_text(GetParam().text); }), GetParam().message);
}

#define HEAD "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\n"
INSTANTIATE_TEST_SUITE_P(
    AllPaths, TextReaderErrors,
    ::testing::Values(
        BadInput{"garbage\n", "mem:1: expected 'ITEM: TIMESTEP' at the start of a frame: 'garbage'"},
        BadInput{"ITEM: UNITS\nsi\nITEM: NUMBER OF ATOMS\n2\n",
                 "mem:3: expected 'ITEM: TIMESTEP' at the start of a frame: 'ITEM: NUMBER OF ATOMS'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp qq ff\n",
                 "mem:3: bad boundary flag 'qq' along y (accepted: pp, or two of f, s, m such as ff or fm): "
                 "'pp qq ff'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp fx ff\n",
                 "mem:3: bad boundary flag 'fx' along y (accepted: pp, or two of f, s, m such as ff or fm): "
                 "'pp fx ff'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pf ff ff\n",
                 "mem:3: bad boundary flag 'pf' along x (accepted: pp, or two of f, s, m such as ff or fm): "
                 "'pf ff ff'"},
        BadInput{"ITEM: TIMESTEP\nabc\n", "mem:2: expected a non-negative integer (at most "
                                          "9223372036854775807) after ITEM: TIMESTEP: 'abc'"},
        BadInput{"ITEM: TIMESTEP\n", "mem:1: unexpected end of file after ITEM: TIMESTEP: ''"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n-3\n",
                 "mem:4: expected a non-negative integer (at most 9223372036854775807) after ITEM: NUMBER OF "
                 "ATOMS: '-3'"},
        BadInput{"ITEM: TIMESTEP\n0\n5\n", "mem:3: expected an 'ITEM:' line: '5'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp\n0 1\n",
                 "mem:3: expected three boundary flags such as 'pp pp ff': 'pp pp'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp ff ff\n",
                 "mem:3: unexpected text after the boundary flags: 'pp pp ff ff'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS xy pp pp pp\n",
                 "mem:3: expected 'xy xz yz' in triclinic box bounds: 'xy pp pp pp'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 x\n",
                 "mem:5: expected 'lo hi' numbers (each a number from -1e50 to 1e50): '0 x'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp ff\n0 1\n-2e50 1\n",
                 "mem:5: expected 'lo hi' numbers (each a number from -1e50 to 1e50): '-2e50 1'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS xy xz yz pp pp ff\n0 1\n",
                 "mem:4: expected 'lo hi tilt' numbers (each a number from -1e50 to 1e50): '0 1'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp ff\n0 1 2\n",
                 "mem:4: unexpected text after the box bounds: '0 1 2'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n",
                 "mem:5: unexpected end of file in ITEM: BOX BOUNDS: ''"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp ff\n0 1\n1 1\n0 1\n",
                 "mem:5: expected lo < hi: '1 1'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS xy xz yz pp pp ff\n0 1 5\n0 1 0\n0 1 0\n",
                 "mem:4: tilt factors as large as the box along x (xy = 5, xz = 0): its bounds, those of the "
                 "tilted cell's bounding box, less their extent leave lo >= hi: '0 1 5'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS xy xz yz pp pp ff\n-1 1 0\n0 1 0\n0 1 -1\n",
                 "mem:5: tilt factors as large as the box along y (yz = -1): its bounds, those of the tilted "
                 "cell's bounding box, less their extent leave lo >= hi: '0 1 0'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: ATOMS id x y z radius\n",
                 "mem:3: ITEM: ATOMS before ITEM: NUMBER OF ATOMS: 'ITEM: ATOMS id x y z radius'"},
        BadInput{HEAD "ITEM: ATOMS type x y z radius\n",
                 "mem:9: no 'id' column: 'ITEM: ATOMS type x y z radius'"},
        BadInput{HEAD "ITEM: ATOMS id x z radius\n",
                 "mem:9: no 'y', 'yu', 'ys' or 'ysu' column: 'ITEM: ATOMS id x z radius'"},
        BadInput{HEAD "ITEM: ATOMS id xs y zsu radius\n",
                 "mem:9: the positions mix scaled columns (xs/xsu, ys/ysu, zs/zsu) with unscaled ones (x/xu, "
                 "y/yu, z/zu): give all three of one kind: 'ITEM: ATOMS id xs y zsu radius'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id xs ys zs radius\n",
                 "mem:5: scaled positions xs/xsu, ys/ysu, zs/zsu need ITEM: BOX BOUNDS before ITEM: ATOMS: "
                 "'ITEM: ATOMS id xs ys zs radius'"},
        BadInput{HEAD "ITEM: ATOMS id x y z\n",
                 "mem:9: no 'radius' or 'diameter' column: 'ITEM: ATOMS id x y z'"},
        BadInput{HEAD "ITEM: ATOMS id x y z x radius\n",
                 "mem:9: duplicate column 'x': 'ITEM: ATOMS id x y z x radius'"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1 0 0 0 1\n2 0 0\n",
                 "mem:11: expected 5 columns, found 3: '2 0 0'"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1 0 0 0 1 7\n",
                 "mem:10: more than 5 columns: '1 0 0 0 1 7'"},
        BadInput{
            HEAD "ITEM: ATOMS id x y z radius\n1 0 0x 0 1\n",
            "mem:10: bad value '0x' in column 3 (y; accepted: a number from -1e50 to 1e50): '1 0 0x 0 1'"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1.5 0 0 0 1\n",
                 "mem:10: bad value '1.5' in column 1 (id; accepted: an integer from -9223372036854775808 to "
                 "9223372036854775807): '1.5 0 0 0 1'"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1 0 0 0 -1\n",
                 "mem:10: bad value '-1' in column 5 (radius; accepted: a number from 1e-50 to 1e50): '1 0 0 "
                 "0 -1'"},
        BadInput{
            HEAD "ITEM: ATOMS id x y z radius\n1 0 0 nan 1\n",
            "mem:10: bad value 'nan' in column 4 (z; accepted: a number from -1e50 to 1e50): '1 0 0 nan 1'"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1 0 0 0 inf\n",
                 "mem:10: bad value 'inf' in column 5 (radius; accepted: a number from 1e-50 to 1e50): '1 0 "
                 "0 0 inf'"},
        BadInput{HEAD "ITEM: ATOMS id x y z ix radius\n1 0 0 0 3000000000 1\n",
                 "mem:10: bad value '3000000000' in column 5 (ix; accepted: an integer from -2147483648 to "
                 "2147483647): '1 0 0 0 3000000000 1'"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1 0 0 0 1\n",
                 "mem:10: unexpected end of file: ITEM: ATOMS announced 2 atoms, found 1: ''"},
        BadInput{HEAD "ITEM: ATOMS id x y z radius\n1 0 0 0 1\nITEM: TIMESTEP\n",
                 "mem:11: ITEM: ATOMS announced 2 atoms, found 1: 'ITEM: TIMESTEP'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z ix radius\n1 0 0 0 1 1\n",
                 "mem:5: image flags ix/iy/iz need ITEM: BOX BOUNDS before ITEM: ATOMS: 'ITEM: ATOMS id x y "
                 "z ix radius'"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n",
                 "mem:4: unexpected end of file before ITEM: ATOMS: ''"},
        BadInput{"ITEM: TIMESTEP\n0\nITEM: TIMESTEP\n",
                 "mem:3: ITEM: TIMESTEP before the ITEM: ATOMS of the previous frame: 'ITEM: TIMESTEP'"}));
#undef HEAD

TEST(TextReader, MessagesShowControlCharactersAndShortenLongValues) {
  // A NUL cut the message short, a carriage return garbled it, a byte-order mark hid in it, a long bad
  // value made it as long (found by adversarial testing).
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n";
  EXPECT_EQ(
      error_of([&] { read_text(head + std::string("1 0\0 1 1 0.5\n", 14)); }),
      "mem:6: bad value '0\\0' in column 2 (x; accepted: a number from -1e50 to 1e50): '1 0\\0 1 1 0.5'");
  EXPECT_EQ(error_of([&] { read_text(head + "1 1.5\r0\x01 1 1 0.5\n"); }),
            "mem:6: bad value '1.5\\r0\\x01' in column 2 (x; accepted: a number from -1e50 to 1e50): '1 "
            "1.5\\r0\\x01 1 1 0.5'");
  EXPECT_EQ(error_of([&] { read_text("\xEF\xBB\xBF" + head); }),
            "mem:1: expected 'ITEM: TIMESTEP' at the start of a frame: '\\ufeffITEM: TIMESTEP'");
  const std::string message =
      error_of([&] { read_text(head + "1 " + std::string(3000, '7') + "x 1 1 0.5\n"); });
  EXPECT_EQ(message.substr(0, 30), "mem:6: bad value '" + std::string(12, '7'));
  EXPECT_LT(message.size(), 400u);
}

TEST(TextReader, ShortensVeryLongOffendingText) {
  const std::string message = error_of([] { read_text(std::string(500, 'a') + "\n"); });
  EXPECT_EQ(message,
            "mem:1: expected 'ITEM: TIMESTEP' at the start of a frame: '" + std::string(120, 'a') + "...'");
}

TEST(TextReader, ReportsMissingAndCorruptFiles) {
  const auto dir = scratch_dir();
  EXPECT_EQ(error_of([&] { read_text_file(dir / "none.dump"); }),
            (dir / "none.dump").string() + ": cannot open: No such file or directory");
  Frame f = lattice_frame(3000, 2, 1, 6);
  const std::string text = dump_text({f}, {"id", "x", "y", "z", "radius"});
  write_gzip(dir / "full.gz", text);
  const std::string packed = read_file(dir / "full.gz");
  write_file(dir / "cut.gz", packed.substr(0, packed.size() / 2));
  // The text that zlib gets out of the cut stream (a prefix of the dump) ends in the line named, which
  // is shown as far as it goes.
  gzFile cut = gzopen((dir / "cut.gz").c_str(), "rb");
  ASSERT_NE(cut, nullptr);
  std::string recovered(text.size(), '\0');
  const int length = gzread(cut, recovered.data(), static_cast<unsigned>(recovered.size()));
  gzclose(cut);
  ASSERT_GT(length, 0);
  recovered.resize(static_cast<std::size_t>(length));
  ASSERT_EQ(text.substr(0, recovered.size()), recovered);
  const std::size_t last_newline = recovered.rfind('\n');
  const auto line = std::count(recovered.begin(), recovered.end(), '\n') + 1;
  EXPECT_GT(line, 100);
  EXPECT_EQ(error_of([&] { read_text_file(dir / "cut.gz"); }),
            (dir / "cut.gz").string() + ":" + std::to_string(line) +
                ": read error: unexpected end of file: '" + recovered.substr(last_newline + 1) + "'");
}

TEST(Series, ReadsFilesInTurnAndRejectsStepsGoingBack) {
  const auto dir = scratch_dir();
  Frame f = lattice_frame(8, 2, 1, 6);
  const std::vector<std::string> columns = {"id", "x", "y", "z", "radius"};
  f.step = 10;
  write_file(dir / "a.dump", dump_text({f, shrunk(f, 1, f.box->lo.data(), 20)}, columns));
  f.step = 30;
  write_file(dir / "b.dump", dump_text({f}, columns));
  FrameSeries series({(dir / "a.dump").string(), (dir / "b.dump").string(), (dir / "a.dump").string()});
  Frame g;
  std::vector<std::int64_t> steps;
  const std::string message = error_of([&] {
    while (series.next(g))
      steps.push_back(g.step);
  });
  EXPECT_EQ(steps, (std::vector<std::int64_t>{10, 20, 30}));
  // The line of the step: a frame of 8 atoms takes 17 lines, its step on its second.
  EXPECT_EQ(message,
            (dir / "a.dump").string() + ":2: step 10 comes after step 30; give the dumps in step order");
  // Inside one file, the third frame's step.
  write_file(dir / "c.dump",
             dump_text({f, shrunk(f, 1, f.box->lo.data(), 40), shrunk(f, 1, f.box->lo.data(), 35)}, columns));
  FrameSeries within({(dir / "c.dump").string()});
  EXPECT_EQ(error_of([&] {
              while (within.next(g))
                ;
            }),
            (dir / "c.dump").string() + ":36: step 35 comes after step 40; give the dumps in step order");
}

TEST(Series, SkipsFramesThatRepeatTheStepBeforeThemAndNamesTheFirst) {
  // Two dump commands, one per run, both write the step between the runs (run1, run2); and two different
  // repeated steps (a, b), of which first_repeated() names the first, not the last.
  const auto dir = scratch_dir();
  Frame f = lattice_frame(8, 2, 1, 6);
  const std::vector<std::string> columns = {"id", "x", "y", "z", "radius"};
  f.step = 10;
  const Frame g = shrunk(f, 0.9, f.box->lo.data(), 20);
  write_file(dir / "run1.dump", dump_text({f, g}, columns));
  write_file(dir / "run2.dump", dump_text({g, g, shrunk(f, 0.8, f.box->lo.data(), 30)}, columns));
  write_file(dir / "a.dump", dump_text({f, f}, columns));
  write_file(dir / "b.dump", dump_text({g, g}, columns));
  // first_repeated_at: "FILE:LINE", LINE that of the step (17 lines a frame of 8 atoms, the step on its
  // second).
  const auto check = [&](const std::vector<std::string> &names, const std::vector<std::int64_t> &steps,
                         const std::string &first_repeated_at, std::int64_t first_repeated_step) {
    std::vector<std::string> paths;
    for (const std::string &name : names)
      paths.push_back((dir / name).string());
    FrameSeries series(paths);
    std::vector<std::int64_t> read;
    for (Frame h; series.next(h);)
      read.push_back(h.step);
    EXPECT_EQ(read, steps) << names.front();
    EXPECT_EQ(series.repeated_steps(), 2u) << names.front();
    EXPECT_EQ(series.first_repeated(),
              (dir / first_repeated_at).string() + ": step " + std::to_string(first_repeated_step));
  };
  check({"run1.dump", "run2.dump"}, {10, 20, 30}, "run2.dump:2", 20);
  check({"a.dump", "b.dump"}, {10, 20}, "a.dump:19", 10);
}

TEST(Series, OpensTheNextFileAheadWithTheSameFramesAndErrors) {
  // With 2 threads the next text file is opened (a gzip file inflated) while one is read: the same
  // frames as on one thread, over gzip, plain and cut gzip files, and the cut one's error when it is
  // reached, after the frames before it.
  const auto dir = scratch_dir();
  const std::vector<std::string> columns = {"id", "x", "y", "z", "radius"};
  Frame f = lattice_frame(300, 2, 1, 6);
  std::vector<std::string> paths;
  for (int k = 0; k < 4; ++k) {
    f.step = 10 * k;
    const std::string text = dump_text({shrunk(f, 1 - 0.01 * k, f.box->lo.data(), 10 * k)}, columns);
    const std::string name = (dir / ("f" + std::to_string(k) + (k % 2 == 0 ? ".dump.gz" : ".dump"))).string();
    if (k % 2 == 0)
      write_gzip(name, text);
    else
      write_file(name, text);
    paths.push_back(name);
  }
  const auto read_all = [](const std::vector<std::string> &files, unsigned threads) {
    FrameSeries series(files, threads);
    std::vector<Frame> frames;
    for (Frame g; series.next(g);)
      frames.push_back(g);
    return frames;
  };
  const std::vector<Frame> one = read_all(paths, 1), two = read_all(paths, 2);
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(two.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(two[k].step, static_cast<std::int64_t>(10 * k));
    EXPECT_EQ(two[k].source, paths[k]);
    expect_same_particles(one[k], two[k], 0);
  }
  const std::string packed = read_file(paths[2]);
  const std::string cut = (dir / "cut.dump.gz").string();
  write_file(cut, packed.substr(0, packed.size() / 2));
  FrameSeries series({paths[0], paths[1], cut, paths[3]}, 2);
  std::vector<std::int64_t> steps;
  const std::string message = error_of([&] {
    for (Frame g; series.next(g);)
      steps.push_back(g.step);
  });
  EXPECT_EQ(steps, (std::vector<std::int64_t>{0, 10}));
  EXPECT_EQ(message.substr(0, cut.size() + 1), cut + ":");
  EXPECT_NE(message.find(": read error: unexpected end of file: '"), std::string::npos);
}

TEST(Series, ReadsTheTypeColumnOnlyWhenAsked) {
  // Without types, the type column is skipped like an unknown one: its text is not checked.
  const auto dir = scratch_dir();
  const std::string head = "ITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id type x y z radius\n";
  write_file(dir / "t.dump", "ITEM: TIMESTEP\n0\n" + head + "1 3 0 0 0 1\n2 4 1 0 0 1\n" +
                                 "ITEM: TIMESTEP\n5\n" + head + "1 abc 0 0 0 1\n2 4 1 0 0 1\n");
  const std::string path = (dir / "t.dump").string();
  Frame g;
  FrameSeries all({path});
  ASSERT_TRUE(all.next(g));
  EXPECT_EQ(plain(g.type), (std::vector<int>{3, 4}));
  EXPECT_EQ(error_of([&] { all.next(g); }),
            path + ":13: bad value 'abc' in column 2 (type; accepted: an integer from -2147483648 to "
                   "2147483647): '1 abc 0 0 0 1'");
  FrameSeries first_only({path});
  ASSERT_TRUE(first_only.next(g));
  EXPECT_EQ(plain(g.type), (std::vector<int>{3, 4}));
  first_only.read_types(false);
  ASSERT_TRUE(first_only.next(g));
  EXPECT_EQ(g.step, 5);
  EXPECT_TRUE(g.type.empty());
  EXPECT_EQ(plain(g.x), (std::vector<double>{0, 1}));
  FrameSeries none({path});
  none.read_types(false);
  for (int frame = 0; frame < 2; ++frame) {
    ASSERT_TRUE(none.next(g));
    EXPECT_TRUE(g.type.empty());
  }
  EXPECT_FALSE(none.next(g));
}

} // namespace
} // namespace sinter::test
