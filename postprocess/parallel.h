// Work on several threads, and sums over many items that come out the same for any number of threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace sinter {

// Runs work(t) for t = 0 .. threads - 1 concurrently, each on a thread of its own when there are several
// (the calling thread waits); rethrows the first exception of any of them once all have ended.
// The calling thread does no work of its own: the shared state of the work (a search grid, a parser) lives
// in its stack frames, and its stack writes, landing in the same cache line by the chance of where the
// stack starts, made the other threads miss on every read (the 2-thread neighbour search of 10^6
// particles took 0.032, 0.055 or 0.095 s depending on the run).
template <class Work> void run_on_threads(unsigned threads, const Work &work) {
  if (threads <= 1) {
    work(0u);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  const auto run = [&](unsigned t) {
    try {
      work(t);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back(run, t);
  } catch (...) { // a thread that could not start: the started ones end before the error goes on
    for (auto &thread : pool)
      thread.join();
    throw;
  }
  for (auto &thread : pool)
    thread.join();
  for (const std::exception_ptr &error : errors)
    if (error)
      std::rethrow_exception(error);
}

// The threads worth starting for n items of light work: at most one per 2^16 items.
inline unsigned useful_threads(std::size_t n, unsigned threads) {
  return static_cast<unsigned>(std::clamp<std::size_t>(threads, 1, (n >> 16) + 1));
}

// Runs part(t, begin, end) for t = 0 .. threads - 1 concurrently, thread t taking the items [begin, end) =
// [n t / threads, n (t + 1) / threads).
template <class Part> void for_each_range(std::size_t n, unsigned threads, const Part &part) {
  run_on_threads(threads, [&](unsigned t) { part(t, n * t / threads, n * (t + 1) / threads); });
}

// Items per chunk of chunked_sum.
inline constexpr std::size_t kSumChunk = std::size_t{1} << 15;

// The sum of part(begin, end) over the chunks [c * kSumChunk, (c + 1) * kSumChunk) of [0, n), added in
// chunk order whatever the number of threads; the chunks run on up to `threads` threads (a contiguous run
// of chunks each). Sum is value-initialised to zero and has +=; `part` may run concurrently.
template <class Sum, class Part> Sum chunked_sum(std::size_t n, unsigned threads, const Part &part) {
  const std::size_t chunks = (n + kSumChunk - 1) / kSumChunk;
  std::vector<Sum> sums(chunks);
  const auto used =
      static_cast<unsigned>(std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(chunks, 1)));
  run_on_threads(used, [&](unsigned t) {
    for (std::size_t c = chunks * t / used; c < chunks * (t + 1) / used; ++c)
      sums[c] = part(c * kSumChunk, std::min(n, (c + 1) * kSumChunk));
  });
  Sum total{};
  for (const Sum &s : sums)
    total += s;
  return total;
}

} // namespace sinter
