# HIL run: scenario loading, the paper plant, and `hitch hil run` end to end (issue 3, items 4-6).
hitch_add_test(hil_run_test
  SOURCES scenario_test.cpp plant_test.cpp paper_run_test.cpp
  DEPS hitch_hil_run hitch_test_support nlohmann_json::nlohmann_json
  TIMEOUT 300)

# The CLI's exit status 2 with file:line: key for an invalid scenario.
foreach(case "negative-speed;negative-speed.yaml:2: speed_mps: must be > 0"
             "tight-radius;tight-radius.yaml:5: path.segments[1].arc.radius_m:")
  list(GET case 0 name)
  list(GET case 1 expected)
  add_test(NAME hil_run.cli_invalid_scenario_exits_2.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_invalid_scenario.sh $<TARGET_FILE:hitch>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/${name}.yaml "${expected}")
endforeach()
