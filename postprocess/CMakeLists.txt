# sinter-post: agglomeration measures of LIGGGHTS dumps (docs/sinter-post.md).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel CommonMisc IOLegacy IOXML)
find_package(Qhull REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nanoflann REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)

# Fuzzing the dump reader (libFuzzer) needs clang, e.g.
#   cmake -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DSINTER_FUZZ=ON
# and instruments everything here with ASan and UBSan. The entry point is replayed over
# tests/postprocess/fuzz_corpus by a ctest in every build.
option(SINTER_FUZZ "Build the libFuzzer target sinter-post-fuzz (clang only)" OFF)
if(SINTER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SINTER_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The analysis core: plain C++ (frames as arrays, readers, measures), no VTK types in its interface.
add_library(sinter_post_core STATIC
  analysis.cpp dump_text.cpp dump_vtk.cpp format.cpp frame.cpp line_reader.cpp neighbours.cpp token_index.cpp
  parse_number.cpp series.cpp volume.cpp vtk_output.cpp)
target_include_directories(sinter_post_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sinter_post_core PRIVATE ${SINTER_WARNINGS})
# The loops of the atom-line parser start at cache-line boundaries: otherwise its speed depends on where
# the linker happens to place it (the same object code parsed 15 % slower in one binary than in another).
set_source_files_properties(dump_text.cpp PROPERTIES COMPILE_OPTIONS "-falign-functions=64;-falign-loops=64")
# sqrt without errno (the distances are never negative): GCC otherwise keeps a call of sqrt for the error
# case in the loops over the pairs, and around that call their sums live in memory, not in registers.
set_source_files_properties(analysis.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
target_link_libraries(sinter_post_core PRIVATE ${VTK_LIBRARIES} Qhull::qhull_r ZLIB::ZLIB PkgConfig::LIBDEFLATE
                                               nanoflann::nanoflann Eigen3::Eigen Threads::Threads)
# glibc's vector math library (libmvec, part of libc6-dev on x86-64) for the angles theta, 4 at a time:
# its AVX2 atan2 came with glibc 2.35. The check runs a call of it on this machine against std::atan2, in
# 4 different lanes: clang 14 at -O0 or with -fsanitize=undefined passes the vectors in memory, where
# libmvec does not read them (theta came out 45 degrees in every frame); the scalar loop serves then.
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_LIBRARIES mvec)
check_cxx_source_runs("
#include <cmath>
#include <immintrin.h>
extern \"C\" [[gnu::target(\"avx2\")]] __m256d _ZGVdN4vv_atan2(__m256d, __m256d);
[[gnu::target(\"avx2\")]] int wrong_lanes() {
  alignas(32) double y[4] = {1, -2, 0.5, 3}, x[4] = {1, 1, -4, -0.25}, angle[4];
  _mm256_store_pd(angle, _ZGVdN4vv_atan2(_mm256_load_pd(y), _mm256_load_pd(x)));
  int wrong = 0;
  for (int k = 0; k < 4; ++k)
    wrong += !(std::fabs(angle[k] - std::atan2(y[k], x[k])) < 1e-14);
  return wrong;
}
int main() { return __builtin_cpu_supports(\"avx2\") ? wrong_lanes() : 1; }" SINTER_LIBMVEC_ATAN2)
unset(CMAKE_REQUIRED_LIBRARIES)
if(SINTER_LIBMVEC_ATAN2)
  target_compile_definitions(sinter_post_core PRIVATE SINTER_LIBMVEC)
  target_link_libraries(sinter_post_core PRIVATE mvec)
endif()

add_executable(sinter-post main.cpp)
target_compile_options(sinter-post PRIVATE ${SINTER_WARNINGS})
target_link_libraries(sinter-post PRIVATE sinter_post_core CLI11::CLI11)

add_library(sinter_post_fuzz_entry OBJECT fuzz_reader.cpp)
target_compile_options(sinter_post_fuzz_entry PRIVATE ${SINTER_WARNINGS})
target_link_libraries(sinter_post_fuzz_entry PUBLIC sinter_post_core)
if(SINTER_FUZZ)
  add_executable(sinter-post-fuzz $<TARGET_OBJECTS:sinter_post_fuzz_entry>)
  target_link_options(sinter-post-fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(sinter-post-fuzz PRIVATE sinter_post_core)
endif()
