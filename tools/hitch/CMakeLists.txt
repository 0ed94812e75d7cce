# The hitch CLI. Each subcommand is one cmd_*.cpp that registers itself with the command
# registry, so adding a subcommand never edits main.cpp or this file.
file(GLOB hitch_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(hitch main.cpp command_registry.cpp ${hitch_command_sources})
target_link_libraries(hitch PRIVATE hitch_warnings hitch_all CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# Every cmd_*.cpp registers itself through a file-local `registered` constant: one object per
# file, also when the rest of the tree is a unity build (CI's sanitizer stage).
set_target_properties(hitch PROPERTIES UNITY_BUILD OFF)

# What `make demo` builds, and nothing else (no tests, fuzzers or benchmarks): the CLI, which
# runs the HIL runs as child processes of itself and draws the plots in-process.
add_custom_target(demo_programs)
add_dependencies(demo_programs hitch)
