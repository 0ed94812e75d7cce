include(GoogleTest)

# Warnings as errors on hitch's own code only; dependencies come in as SYSTEM includes.
add_library(hitch_warnings INTERFACE)
target_compile_options(hitch_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough -Werror)
# The repository root is the include root: #include "components/ocp/qp.hpp".
target_include_directories(hitch_warnings INTERFACE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)

# hitch_add_library(NAME SOURCES a.cpp ... DEPS x y [AGGREGATE])
# A static library of hitch's own code. AGGREGATE adds it to hitch_all (CLI and bench link that).
function(hitch_add_library name)
  cmake_parse_arguments(ARG "AGGREGATE;HEADER_ONLY" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_HEADER_ONLY)
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE hitch_warnings ${ARG_DEPS})
  else()
    add_library(${name} STATIC ${ARG_SOURCES})
    target_link_libraries(${name} PUBLIC hitch_warnings ${ARG_DEPS})
  endif()
  if(ARG_AGGREGATE)
    target_link_libraries(hitch_all INTERFACE ${name})
  endif()
endfunction()

# hitch_add_test(NAME SOURCES a.cpp ... DEPS x y [LABELS l] [TIMEOUT s])
# A GoogleTest executable; each TEST becomes its own ctest entry (discovered before the run,
# so building never executes test binaries).
function(hitch_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE hitch_warnings ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(properties TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "HITCH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES ${properties})
endfunction()

# hitch_add_fuzz_target(NAME SOURCES fuzz.cpp DEPS x CORPUS dir)
# The source defines LLVMFuzzerTestOneInput. With HITCH_FUZZ (clang) it becomes a libFuzzer
# binary; otherwise it is linked with a driver that replays every file of the corpus, and
# that replay is a ctest regression test.
function(hitch_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "CORPUS" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE hitch_warnings ${ARG_DEPS})
  if(HITCH_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_property(GLOBAL APPEND PROPERTY HITCH_FUZZ_TARGETS "${name}=${ARG_CORPUS}")
  else()
    target_sources(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/fuzz_replay_main.cpp)
    add_test(NAME ${name}.corpus COMMAND ${name} ${ARG_CORPUS})
    set_tests_properties(${name}.corpus PROPERTIES TIMEOUT 120 LABELS fuzz-corpus)
  endif()
endfunction()

# Adds every child folder that has a CMakeLists.txt, in name order.
function(hitch_add_child_folders)
  file(GLOB children LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
