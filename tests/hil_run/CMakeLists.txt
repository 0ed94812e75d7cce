# HIL run: scenario loading, the paper plant, and `hitch hil run` end to end.
hitch_add_test(hil_run_test
  SOURCES scenario_test.cpp fault_spec_test.cpp paper_run_test.cpp fault_run_test.cpp pxi_run_test.cpp fault_judge_test.cpp
          graph_run_test.cpp install_vehicle.cpp ride_through_run_test.cpp
          dynamic_scenario_test.cpp estimation_statistics_test.cpp external_modes_test.cpp
  DEPS hitch_hil_run hitch_app_hil_run hitch_can_bus hitch_test_support nlohmann_json::nlohmann_json
  TIMEOUT 300)

# The CLI's exit status 2 with file:line: key for an invalid scenario.
foreach(case "negative-speed;negative-speed.yaml:2: speed_mps: must be > 0"
             "tight-radius;tight-radius.yaml:5: path.segments[1].arc.radius_m:"
             "fault-field-of-another-kind;fault-field-of-another-kind.yaml:4: faults[1].antenna: not a field of solver_overrun"
             "fault-unknown-kind;fault-unknown-kind.yaml:4: faults[1].kind: 'meteor_strike' is not one of"
             "unreachable-speed;unreachable-speed.yaml:2: speed_mps: 3 m/s is more than the drive reaches"
             "negative-trailer-mass;negative-trailer-mass.yaml:4: plant.dynamics.trailer_mass_kg: must be > 0")
  list(GET case 0 name)
  list(GET case 1 expected)
  add_test(NAME hil_run.cli_invalid_scenario_exits_2.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_invalid_scenario.sh $<TARGET_FILE:hitch>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/${name}.yaml "${expected}")
endforeach()

# The reference validator (python3-jsonschema) agrees with the scenario schema: every fault kind
# of the spec and the shipped scenarios pass; a field of another kind is refused (allOf/if-then).
add_test(NAME hil_run.scenario_schema_accepts_every_fault_kind
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_json.py ${CMAKE_SOURCE_DIR}/schemas/scenario.schema.json
          ${CMAKE_CURRENT_SOURCE_DIR}/data/every-fault-kind.yaml ${CMAKE_SOURCE_DIR}/hil/scenarios/paper-default.yaml)
add_test(NAME hil_run.scenario_schema_refuses_a_field_of_another_kind
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_json.py ${CMAKE_SOURCE_DIR}/schemas/scenario.schema.json
          ${CMAKE_CURRENT_SOURCE_DIR}/data/fault-field-of-another-kind.yaml)
set_tests_properties(hil_run.scenario_schema_refuses_a_field_of_another_kind PROPERTIES WILL_FAIL TRUE)

# The CLI's exit status 2 with file:line: key for a vehicle deployment the runtime refuses.
foreach(case "unknown-type;deployment-unknown-type.yaml:15: components[5].type: unknown component type 'referense'"
             "type-mismatch;deployment-type-mismatch.yaml:31: connections[8]: type mismatch"
             "cycle;deployment-cycle.yaml:35: connections[12]: data-flow cycle")
  list(GET case 0 name)
  list(GET case 1 expected)
  add_test(NAME hil_run.cli_invalid_deployment_exits_2.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_invalid_deployment.sh $<TARGET_FILE:hitch>
            ${CMAKE_SOURCE_DIR}/hil/scenarios/paper-default.yaml
            ${CMAKE_CURRENT_SOURCE_DIR}/data/deployment-${name}.yaml "${expected}")
endforeach()

# SIGINT/SIGTERM (once, twice, three times) to `hitch hil run` in lockstep, real time and real
# time with an external vehicle: exit 130/143, summary.json "interrupted" with the figures so far,
# the logs whole, can.sock and the gps-* links removed.
add_test(NAME hil_run.cli_signals_stop_the_run_and_keep_what_it_had
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hil_run_signals.py $<TARGET_FILE:hitch> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/hil_run_signals)
set_tests_properties(hil_run.cli_signals_stop_the_run_and_keep_what_it_had PROPERTIES
  TIMEOUT 120 PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:")

# The scenario suite (hil/campaigns/suite.yaml, 66 lockstep runs: kinematic and dynamic plant, every
# controller set): all complete safely, the cross slope and the loaded trailer act only on the
# dynamic plant, and campaign.md holds the suite's table. About 100 s with two runs at once.
add_test(NAME hil_run.scenario_suite_campaign
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/suite_campaign_check.py $<TARGET_FILE:hitch>
          ${CMAKE_SOURCE_DIR}/hil/campaigns/suite.yaml)
set_tests_properties(hil_run.scenario_suite_campaign PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# A fault injected into a running real-time HIL (hitch hil inject), refused when invalid,
# judged in summary.json like a scheduled one.
add_test(NAME hil_run.live_inject_into_a_realtime_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/live_inject_test.py $<TARGET_FILE:hitch>
          ${CMAKE_SOURCE_DIR}/tests/system/data/short-drive.yaml ${CMAKE_CURRENT_BINARY_DIR}/live_inject)
set_tests_properties(hil_run.live_inject_into_a_realtime_run PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "PASS")

# The whole stack drives both plants alike: the paper path at 0.5 m/s through `hitch hil run`
# on the kinematic plant and on the dynamic one (firm, high-friction ground), the true antenna
# positions within 2 cm at every sample. The plants' own reduction, open loop at 1 cm, is
# PlantReductionTest (hil/plant); here the estimator learns the dynamic plant's effective kappa,
# 0.010-0.015 below the kinematic one's (the trailer's drag), and the controllers steer for it
# (measured gap 15.6 mm). About 10 s.
add_test(NAME hil_run.dynamic_plant_reduces_to_the_kinematic
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plant_reduction_check.py $<TARGET_FILE:hitch>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/reduction-kinematic.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/data/reduction-dynamic-firm.yaml 0.02)
add_test(NAME hil_run.record_and_replay_a_faulted_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli_check.py $<TARGET_FILE:hitch> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/replay-check)
