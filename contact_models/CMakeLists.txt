# The sintering law (plain C++), its LIGGGHTS adapters, and the two ways to use them:
# build/bin/liggghts-sinter (drop-in executable) and build/bin/libliggghts_sintering.so (LD_PRELOAD plugin).
find_package(MPI REQUIRED COMPONENTS CXX)

find_path(LIGGGHTS_INCLUDE_DIR lammps.h PATH_SUFFIXES liggghts REQUIRED)
find_library(LIGGGHTS_LIBRARY NAMES liggghts REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/LiggghtsStyleHeaders.cmake)
set(LIGGGHTS_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated/liggghts)
liggghts_generate_style_headers(${LIGGGHTS_INCLUDE_DIR} ${LIGGGHTS_GENERATED_DIR})

# The law without LIGGGHTS types, unit-tested on its own (tests/law).
add_library(sintering_law STATIC sintering_law.cpp sintering_parameters.cpp quasi_static_solver.cpp)
target_include_directories(sintering_law PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sintering_law PRIVATE ${SINTER_WARNINGS})

# Compile definitions must match Debian's build of LIGGGHTS (docs/liggghts-extension notes):
# never SUPERQUADRIC_ACTIVE_FLAG or NONSPHERICAL_ACTIVE_FLAG, they change struct layouts.
add_library(liggghts_api INTERFACE)
target_include_directories(liggghts_api SYSTEM INTERFACE ${LIGGGHTS_GENERATED_DIR} ${LIGGGHTS_INCLUDE_DIR})
target_compile_definitions(liggghts_api INTERFACE LAMMPS_VTK LAMMPS_JPEG LAMMPS_SMALLBIG OMPI_SKIP_MPICXX)
target_compile_options(liggghts_api INTERFACE -Wno-register)
target_link_libraries(liggghts_api INTERFACE ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)

set(SINTER_ADAPTER_SOURCES sintering_liggghts.cpp fix_sinter_implicit.cpp fix_sinter_adapt.cpp register_sintering.cpp
                           mpi_abort_flush.cpp)

add_executable(liggghts-sinter liggghts_sinter_main.cpp ${SINTER_ADAPTER_SOURCES})
target_link_libraries(liggghts-sinter PRIVATE sintering_law liggghts_api)
target_compile_options(liggghts-sinter PRIVATE ${SINTER_WARNINGS})

add_library(liggghts_sintering SHARED ${SINTER_ADAPTER_SOURCES})
target_link_libraries(liggghts_sintering PRIVATE sintering_law liggghts_api)
target_compile_options(liggghts_sintering PRIVATE ${SINTER_WARNINGS})
# Hidden visibility keeps the plugin's copies of LIGGGHTS' inline templates from overriding the library's.
set_target_properties(liggghts_sintering PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# Link-time optimisation lets the per-contact code of the law inline into the LIGGGHTS adapters.
include(CheckIPOSupported)
check_ipo_supported(RESULT SINTER_IPO_SUPPORTED OUTPUT SINTER_IPO_MESSAGE LANGUAGES CXX)
if(SINTER_IPO_SUPPORTED)
  set_property(TARGET sintering_law liggghts-sinter liggghts_sintering PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
