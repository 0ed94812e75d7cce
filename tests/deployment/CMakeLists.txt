# `hitch doctor` end to end: against pseudo-terminal receivers, bad deployment files and this
# machine's missing AF_CAN.
hitch_add_test(doctor_test SOURCES doctor_test.cpp DEPS hitch_gps hitch_can_transport hitch_test_support)
target_compile_definitions(doctor_test PRIVATE HITCH_BINARY="$<TARGET_FILE:hitch>")
add_dependencies(doctor_test hitch)
