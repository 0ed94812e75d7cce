# hitch_hil_run: `hitch hil run`, the rich plant behind the PXI devices with the vehicle under test.
set(hitch_dbc ${CMAKE_SOURCE_DIR}/schemas/hitch.dbc)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${hitch_dbc})
file(READ ${hitch_dbc} HITCH_DBC_TEXT)
configure_file(hitch_dbc.hpp.in ${CMAKE_BINARY_DIR}/generated/hil/run/hitch_dbc.hpp @ONLY)

hitch_add_library(hitch_hil_run
  SOURCES hil_run.cpp run_summary.cpp trace_csv.cpp sha256_file.cpp fault_injector.cpp fault_judge.cpp
          vehicle_under_test.cpp run_recorder.cpp run_events.cpp run_logs.cpp run_availability.cpp
          run_mcap.cpp live_faults.cpp estimation_statistics.cpp external_modes.cpp
  DEPS hitch_hil_scenario hitch_hil_plant hitch_hil_pxi hitch_path hitch_supervisor_contract
       hitch_hil_report hitch_mcap hitch_foxglove_messages hitch_dds nlohmann_json::nlohmann_json OpenSSL::Crypto
  AGGREGATE)
