// Which instruction sets the hand-vectorised kernels may use.
#pragma once

#include <cstdlib>

namespace sinter {

// True where the processor has AVX2 and SINTER_POST_SCALAR is not set: the tests set it to run the
// portable kernels too.
inline bool avx2_enabled() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx2") && std::getenv("SINTER_POST_SCALAR") == nullptr;
#else
  return false;
#endif
}

} // namespace sinter
