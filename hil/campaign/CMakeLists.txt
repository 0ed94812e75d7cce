# hitch_hil_campaign: `hitch campaign run|merge|status|slurm`: spec, draws, child-process pool,
# campaign.json/md, shards and their merge, Slurm job arrays.
set(campaign_schema ${CMAKE_SOURCE_DIR}/schemas/campaign.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${campaign_schema})
file(READ ${campaign_schema} HITCH_CAMPAIGN_SCHEMA_JSON)
configure_file(campaign_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/hil/campaign/campaign_schema.hpp @ONLY)

hitch_add_library(hitch_hil_campaign
  SOURCES campaign_spec.cpp scenario_draw.cpp process_pool.cpp campaign_report.cpp campaign_markdown.cpp campaign.cpp
          controller_comparison.cpp campaign_identity.cpp campaign_shard.cpp campaign_files.cpp campaign_merge.cpp
          campaign_status.cpp campaign_slurm.cpp
          campaign_availability.cpp ride_through_class.cpp suite_comparison.cpp
  DEPS hitch_config hitch_hil_scenario hitch_hil_report hitch_path yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
       OpenSSL::Crypto
  AGGREGATE)
# Where `hitch demo` finds hil/scenarios/paper-default.yaml when not run from the repository root.
target_compile_definitions(hitch_hil_campaign PRIVATE HITCH_CAMPAIGN_SOURCE_ROOT="${CMAKE_SOURCE_DIR}")

hitch_add_test(hil_campaign_test
  SOURCES test/campaign_spec_test.cpp test/scenario_draw_test.cpp test/process_pool_test.cpp test/campaign_report_test.cpp
          test/shard_parse_test.cpp
          test/campaign_availability_test.cpp test/suite_comparison_test.cpp
  DEPS hitch_hil_campaign)

# These tests start real runs: they need the hitch binary, whose path they are given.
hitch_add_test(hil_campaign_run_test
  SOURCES test/campaign_run_test.cpp
  DEPS hitch_hil_campaign
  TIMEOUT 300)
add_dependencies(hil_campaign_run_test hitch)
target_compile_definitions(hil_campaign_run_test PRIVATE HITCH_CLI_PATH="$<TARGET_FILE:hitch>")

# Shards, merge, status and signals against real runs of the hitch binary.
foreach(run_test hil_campaign_shard_test hil_campaign_signal_test)
  string(REPLACE "hil_campaign_" "" source ${run_test})
  hitch_add_test(${run_test}
    SOURCES test/campaign_${source}.cpp
    DEPS hitch_hil_campaign
    TIMEOUT 300)
  add_dependencies(${run_test} hitch)
  target_compile_definitions(${run_test} PRIVATE HITCH_CLI_PATH="$<TARGET_FILE:hitch>")
endforeach()
