## MeltDEM: coupled DEM / flow simulation on deal.II
cmake_minimum_required(VERSION 3.13)

# Release unless asked otherwise; must precede DEAL_II_INITIALIZE_CACHED_VARIABLES.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
foreach(_feature MPI P4EST TRILINOS)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "\nMeltDEM needs deal.II configured with ${_feature} "
      "(DEAL_II_WITH_${_feature}=ON), but the deal.II found at ${DEAL_II_PATH} "
      "has it switched off. On Debian bookworm install libdeal.ii-dev "
      "(scripts/setup does this).\n")
  endif()
endforeach()

DEAL_II_INITIALIZE_CACHED_VARIABLES()

# deal.II's Debian flags carry -g; debug info doubles compile time for no gain
# in Release builds of this project.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  string(REGEX REPLACE "(^| )-g( |$)" " " DEAL_II_CXX_FLAGS "${DEAL_II_CXX_FLAGS}")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # base_dir: paths inside the source tree enter the hash relative to the
  # build directory, so that clones in other places share the cache
  set(CMAKE_CXX_COMPILER_LAUNCHER
      env "CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR}" "${CCACHE_PROGRAM}")
  message(STATUS "MeltDEM: using ccache (${CCACHE_PROGRAM})")
endif()

project(MeltDEM VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(MELTDEM_ENABLE_TESTS "Build and register the test suite" ON)
option(MELTDEM_ENABLE_BENCHMARKS "Build the benchmark programs" ON)
option(MELTDEM_NATIVE "Compile for the instruction set of this machine (-march=native)" OFF)
if(MELTDEM_NATIVE)
  add_compile_options(-march=native)
endif()


file(GLOB_RECURSE MELTDEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
add_library(meltdem SHARED ${MELTDEM_SOURCES})
# The AVX2 variant of the batched contact kernel; chosen at run time only on
# CPUs that have AVX2 and FMA, so the library still runs on any x86-64.
set_source_files_properties(${CMAKE_SOURCE_DIR}/source/dem/contact_batch_avx2.cc
  PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")

target_include_directories(meltdem PUBLIC ${CMAKE_SOURCE_DIR}/include)
# scripts (plots) are found in the source tree
target_compile_definitions(meltdem PRIVATE MELTDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

DEAL_II_SETUP_TARGET(meltdem)

add_executable(meltdem_app applications/meltdem.cc)
set_target_properties(meltdem_app PROPERTIES OUTPUT_NAME meltdem)
target_link_libraries(meltdem_app meltdem)
DEAL_II_SETUP_TARGET(meltdem_app)

if(MELTDEM_ENABLE_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(MELTDEM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
