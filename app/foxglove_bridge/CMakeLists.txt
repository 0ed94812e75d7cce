# `hitch foxglove`: the Foxglove WebSocket bridge over hitch's DDS topics and the bench page.
if(NOT CycloneDDS_FOUND)
  return()
endif()
find_package(websocketpp CONFIG QUIET)
if(NOT websocketpp_FOUND OR NOT EXISTS /usr/include/asio.hpp)
  message(STATUS "websocketpp or standalone asio not found: hitch foxglove is not built")
  return()
endif()

find_package(Threads REQUIRED)
set(bench_page ${CMAKE_CURRENT_SOURCE_DIR}/bench_page.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${bench_page})
file(READ ${bench_page} HITCH_BENCH_PAGE_HTML)
configure_file(bench_page_html.hpp.in ${CMAKE_BINARY_DIR}/generated/app/foxglove_bridge/bench_page_html.hpp @ONLY)

# websocketpp 0.8 does not compile as C++20: its translation unit is C++17, on its own.
add_library(hitch_foxglove_ws STATIC ws_server.cpp)
target_link_libraries(hitch_foxglove_ws PUBLIC hitch_warnings websocketpp::websocketpp Threads::Threads)
set_target_properties(hitch_foxglove_ws PROPERTIES CXX_STANDARD 17)
# GCC's flow warnings fire inside asio's inlined scheduler, not in this file's code.
set_source_files_properties(ws_server.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")

hitch_add_library(hitch_foxglove_bridge
  SOURCES foxglove_server.cpp dds_telemetry.cpp operator_service.cpp bench_page.cpp command_process.cpp
  DEPS hitch_foxglove_ws hitch_foxglove_messages hitch_operator_station hitch_dds hitch_gps hitch_model fmt::fmt
       nlohmann_json::nlohmann_json OpenSSL::Crypto
  AGGREGATE)

# The protocol layer byte by byte and the slow-client limit, over loopback sockets.
hitch_add_test(foxglove_bridge_test
  SOURCES test/foxglove_protocol_test.cpp test/slow_client_test.cpp
  DEPS hitch_foxglove_bridge nlohmann_json::nlohmann_json
  LABELS foxglove
  TIMEOUT 60)
