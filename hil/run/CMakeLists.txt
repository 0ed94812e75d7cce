# hitch_hil_run: `hitch hil run` v1, the paper plant in lockstep with the control stack.
hitch_add_library(hitch_hil_run
  SOURCES hil_run.cpp run_summary.cpp trace_csv.cpp sha256_file.cpp fault_injector.cpp fault_judge.cpp
          vehicle_side.cpp run_recorder.cpp run_events.cpp
  DEPS hitch_hil_scenario hitch_hil_plant hitch_control_stack hitch_supervisor hitch_hil_report nlohmann_json::nlohmann_json OpenSSL::Crypto
  AGGREGATE)
