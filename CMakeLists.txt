cmake_minimum_required(VERSION 3.25)
project(hitch VERSION 0.1.0 LANGUAGES C CXX)

# hitch: real-time control stack for an autonomous tractor-trailer (Kayacan et al. 2014).
# Parts are folders; each folder's CMakeLists adds its children, so a new component is a
# new folder with its own CMakeLists.txt and nothing else to edit.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HITCH_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
set(HITCH_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(HITCH_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(HITCH_BUILD_BENCH "Build hitch_bench" ON)

# A compiler cache where one is installed: rebuilds of unchanged files in another clone or
# build folder of the same tree then cost nothing. The build does not depend on it.
find_program(HITCH_CCACHE ccache)
if(HITCH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${HITCH_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HITCH_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(HitchDependencies)
include(HitchTargets)

if(HITCH_NATIVE)
  add_compile_options(-march=native)
endif()
if(HITCH_SANITIZE)
  add_compile_options(-fsanitize=${HITCH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HITCH_SANITIZE})
endif()

enable_testing()

# Aggregate of every hitch library, for the CLI and the benchmarks.
add_library(hitch_all INTERFACE)

add_subdirectory(contracts)
add_subdirectory(framework)
add_subdirectory(components)
add_subdirectory(supervisor)
add_subdirectory(hil)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(tools)
if(HITCH_BUILD_BENCH AND NOT HITCH_SANITIZE)
  add_subdirectory(bench)
endif()

# The libFuzzer targets of this build, one "name=corpus" per line, for scripts/run-fuzzers.sh.
get_property(hitch_fuzz_targets GLOBAL PROPERTY HITCH_FUZZ_TARGETS)
list(JOIN hitch_fuzz_targets "\n" hitch_fuzz_lines)
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${hitch_fuzz_lines}\n")
