#include "test_util.h"

#include "dump_text.h"

#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

namespace sinter::test {

std::filesystem::path scratch_dir() {
  const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "sinter-post-tests" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write_file(const std::filesystem::path &path, const std::string &text) {
  std::ofstream(path, std::ios::binary) << text;
}

void write_gzip(const std::filesystem::path &path, const std::string &text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
}

std::string read_file(const std::filesystem::path &path) {
  std::ostringstream s;
  s << std::ifstream(path, std::ios::binary).rdbuf();
  return s.str();
}

namespace {
std::vector<Frame> read_all(TextDumpReader &reader) {
  std::vector<Frame> frames;
  Frame f;
  while (reader.next(f))
    frames.push_back(f);
  return frames;
}
} // namespace

std::vector<Frame> read_text_file(const std::string &path) {
  TextDumpReader reader(path);
  return read_all(reader);
}

std::vector<Frame> read_text(const std::string &text) {
  // The two ways of reading must agree, in frames and in errors: all bytes in memory at once (like a
  // mapped file) and streamed through the line buffer (like a gzip file).
  std::vector<Frame> streamed;
  std::string streamed_error;
  try {
    TextDumpReader reader(memory_source(text, true), "mem");
    streamed = read_all(reader);
  } catch (const InputError &e) {
    streamed_error = e.what();
  }
  TextDumpReader reader(memory_source(text), "mem");
  std::vector<Frame> frames;
  try {
    frames = read_all(reader);
  } catch (const InputError &e) {
    EXPECT_EQ(streamed_error, e.what()) << "streamed and in memory";
    throw;
  }
  EXPECT_EQ(streamed_error, "") << "streamed";
  EXPECT_EQ(streamed.size(), frames.size()) << "streamed";
  for (std::size_t k = 0; k < std::min(streamed.size(), frames.size()); ++k) {
    EXPECT_EQ(streamed[k].step, frames[k].step);
    expect_same_particles(streamed[k], frames[k], 0);
  }
  return frames;
}

Frame reordered(const Frame &f, const std::vector<std::size_t> &order) {
  Frame g = f;
  for (std::size_t k = 0; k < order.size(); ++k) {
    g.id[k] = f.id[order[k]];
    g.x[k] = f.x[order[k]];
    g.y[k] = f.y[order[k]];
    g.z[k] = f.z[order[k]];
    g.radius[k] = f.radius[order[k]];
    if (!f.type.empty())
      g.type[k] = f.type[order[k]];
  }
  return g;
}

Frame sorted_by_id(const Frame &f) {
  std::vector<std::size_t> order(f.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f.id[a] < f.id[b]; });
  return reordered(f, order);
}

void expect_same_particles(const Frame &a, const Frame &b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.id, b.id);
  if (!a.type.empty() && !b.type.empty()) {
    EXPECT_EQ(a.type, b.type);
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.x[i], b.x[i], tolerance) << "particle " << i;
    EXPECT_NEAR(a.y[i], b.y[i], tolerance) << "particle " << i;
    EXPECT_NEAR(a.z[i], b.z[i], tolerance) << "particle " << i;
    EXPECT_NEAR(a.radius[i], b.radius[i], tolerance) << "particle " << i;
  }
}

} // namespace sinter::test
