# The vehicle kit (deployments/vehicle/) and `hitch doctor`, end to end: the install script
# into a scratch root, the units through systemd-analyze, the udev rules through a strict
# checker, and the doctor against pseudo-terminal receivers, bad deployment files and this
# machine's missing AF_CAN.
add_test(NAME deployment.kit_installs_into_a_scratch_root
  COMMAND bash ${CMAKE_SOURCE_DIR}/deployments/vehicle/test/kit_test.sh $<TARGET_FILE:hitch>)
set_tests_properties(deployment.kit_installs_into_a_scratch_root PROPERTIES
  PASS_REGULAR_EXPRESSION "kit_test: all passed" FAIL_REGULAR_EXPRESSION "FAIL:" TIMEOUT 120)

hitch_add_test(doctor_test SOURCES doctor_test.cpp DEPS hitch_gps hitch_can_transport hitch_test_support)
target_compile_definitions(doctor_test PRIVATE HITCH_BINARY="$<TARGET_FILE:hitch>")
add_dependencies(doctor_test hitch)
