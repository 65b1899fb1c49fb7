// Helpers shared by the sinter-post tests.
#pragma once

#include "frame.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace sinter::test {

// A fresh, empty directory for one test.
std::filesystem::path scratch_dir();
void write_file(const std::filesystem::path &path, const std::string &text);
void write_gzip(const std::filesystem::path &path, const std::string &text);
std::string read_file(const std::filesystem::path &path);

// All frames of a dump text file / of a text given in memory (named "mem"; read both in memory and
// streamed, which must agree).
std::vector<Frame> read_text_file(const std::string &path);
std::vector<Frame> read_text(const std::string &text);

// The values of a frame's array (which leaves new entries uninitialised) as a plain vector, to compare.
template <class T, class Allocator> std::vector<T> plain(const std::vector<T, Allocator> &values) {
  return {values.begin(), values.end()};
}

// The message of the InputError that `f` throws (fails the test when it throws none).
template <class F> std::string error_of(F &&f) {
  try {
    f();
  } catch (const InputError &e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

// The frame with its particles in the order `order` (particle k of the result is order[k] of f).
Frame reordered(const Frame &f, const std::vector<std::size_t> &order);

// The particles in increasing id order.
Frame sorted_by_id(const Frame &f);

// Positions, ids, radii (and types, when both have them) equal within `tolerance` (absolute).
void expect_same_particles(const Frame &a, const Frame &b, double tolerance);

} // namespace sinter::test
