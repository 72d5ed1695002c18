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


# One library per module, each linked only to the modules below it (the
# dependency direction of doc/architecture.md). A module's sources and
# headers may include only its own and those of its dependencies:
# cmake/check_module_includes.cmake refuses the build otherwise, and every
# library is linked with --no-undefined, so a symbol taken from a module
# above fails to link.
set(MELTDEM_MODULES core io dem level_set flow two_phase coupling)
set(MELTDEM_DEPENDS_core)
set(MELTDEM_DEPENDS_io core)
set(MELTDEM_DEPENDS_dem core io)
set(MELTDEM_DEPENDS_level_set core io)
set(MELTDEM_DEPENDS_flow core io level_set)
set(MELTDEM_DEPENDS_two_phase core io level_set flow)
set(MELTDEM_DEPENDS_coupling core io dem level_set flow two_phase)

set(_include_check_args)
foreach(_module ${MELTDEM_MODULES})
  string(REPLACE ";" "," _deps "${MELTDEM_DEPENDS_${_module}}")
  list(APPEND _include_check_args "-DDEPENDS_${_module}=${_deps}")
endforeach()
file(GLOB_RECURSE _all_module_files CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc ${CMAKE_SOURCE_DIR}/source/*.h
  ${CMAKE_SOURCE_DIR}/include/meltdem/*.h)
string(REPLACE ";" "," _module_list "${MELTDEM_MODULES}")
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/module_includes.stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DMODULES=${_module_list} ${_include_check_args}
          -P ${CMAKE_SOURCE_DIR}/cmake/check_module_includes.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/module_includes.stamp
  DEPENDS ${_all_module_files} ${CMAKE_SOURCE_DIR}/cmake/check_module_includes.cmake
  COMMENT "Checking that each module includes only the modules below it")
add_custom_target(meltdem_module_includes
  DEPENDS ${CMAKE_BINARY_DIR}/module_includes.stamp)

add_library(meltdem INTERFACE)
foreach(_module ${MELTDEM_MODULES})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/${_module}/*.cc)
  if(NOT _sources)
    continue()
  endif()
  set(_target meltdem_${_module})
  add_library(${_target} SHARED ${_sources})
  add_dependencies(${_target} meltdem_module_includes)
  target_include_directories(${_target} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  foreach(_dep ${MELTDEM_DEPENDS_${_module}})
    if(TARGET meltdem_${_dep})
      target_link_libraries(${_target} meltdem_${_dep})
    endif()
  endforeach()
  target_link_options(${_target} PRIVATE "LINKER:--no-undefined")
  DEAL_II_SETUP_TARGET(${_target})
  target_link_libraries(meltdem INTERFACE ${_target})
endforeach()
# The AVX2 variant of the batched contact kernel; chosen at run time only on
# CPUs that have AVX2 and FMA, so the library still runs on any x86-64.
set_source_files_properties(${CMAKE_SOURCE_DIR}/source/dem/contact_batch_avx2.cc
  PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
# scripts (plots) are found in the source tree
target_compile_definitions(meltdem_dem PRIVATE MELTDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# the meltdem application: command line and the registry of scene kinds
file(GLOB _application_sources CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/applications/*.cc)
add_executable(meltdem_app ${_application_sources})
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
