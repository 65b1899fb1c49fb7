// Sums over many items on several threads that come out the same for any number of threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace sinter {

// Items per chunk of chunked_sum.
inline constexpr std::size_t kSumChunk = std::size_t{1} << 15;

// The sum of part(begin, end) over the chunks [c * kSumChunk, (c + 1) * kSumChunk) of [0, n), added in
// chunk order whatever the number of threads; the chunks run on up to `threads` threads (a contiguous run
// of chunks each). Sum is value-initialised to zero and has +=; `part` may run concurrently.
template <class Sum, class Part> Sum chunked_sum(std::size_t n, unsigned threads, const Part &part) {
  const std::size_t chunks = (n + kSumChunk - 1) / kSumChunk;
  std::vector<Sum> sums(chunks);
  const std::size_t used = std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(chunks, 1));
  const auto run = [&](std::size_t t) {
    for (std::size_t c = chunks * t / used; c < chunks * (t + 1) / used; ++c)
      sums[c] = part(c * kSumChunk, std::min(n, (c + 1) * kSumChunk));
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < used; ++t)
    pool.emplace_back(run, t);
  run(0);
  for (auto &thread : pool)
    thread.join();
  Sum total{};
  for (const Sum &s : sums)
    total += s;
  return total;
}

} // namespace sinter
