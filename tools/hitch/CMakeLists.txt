# The hitch CLI. Each subcommand is one cmd_*.cpp that registers itself with the command
# registry, so adding a subcommand never edits main.cpp or this file.
file(GLOB hitch_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(hitch main.cpp command_registry.cpp ${hitch_command_sources})
target_link_libraries(hitch PRIVATE hitch_warnings hitch_all CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
