cmake_minimum_required(VERSION 3.18)
project(liggghts_sintering VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Everything a user runs lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(SINTER_WARNINGS -Wall -Wextra -Wpedantic)

option(SINTER_BUILD_CONTACT_MODELS "Build the LIGGGHTS sintering contact models" ON)
option(SINTER_BUILD_POSTPROCESS "Build the sinter-post post-processor" ON)

enable_testing()

if(SINTER_BUILD_CONTACT_MODELS)
  add_subdirectory(contact_models)
endif()
if(SINTER_BUILD_POSTPROCESS AND EXISTS ${CMAKE_SOURCE_DIR}/postprocess/CMakeLists.txt)
  add_subdirectory(postprocess)
endif()
add_subdirectory(tests)
