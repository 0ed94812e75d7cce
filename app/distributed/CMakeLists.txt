# hitch_distributed: the cooperative tractor (cDiNMPC) and independent trailer (iDiNMPC)
# controllers as two processes exchanging plans over DDS, and the paper-path loop
# that compares them with the single-process cooperative set.
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_library(hitch_distributed
  SOURCES tractor_side.cpp trailer_side.cpp dds_link.cpp distributed_tractor.cpp trailer_process.cpp
          paper_loop.cpp child_process.cpp comparison.cpp
  DEPS hitch_dds hitch_nmpc hitch_control_stack hitch_demo hitch_reference
  AGGREGATE)

# The trailer process of the two-process tests (the CLI's `hitch distributed trailer` runs the
# same run_trailer_process; a test binary of its own keeps the tests off the whole CLI).
add_executable(hitch_distributed_trailer_node test/trailer_node.cpp)
target_link_libraries(hitch_distributed_trailer_node PRIVATE hitch_warnings hitch_distributed)

hitch_add_test(distributed_test
  SOURCES test/exchange_test.cpp test/two_process_test.cpp
  DEPS hitch_distributed hitch_test_support
  LABELS dds
  TIMEOUT 120)
target_compile_definitions(distributed_test PRIVATE
  HITCH_DISTRIBUTED_TRAILER_NODE="$<TARGET_FILE:hitch_distributed_trailer_node>")
add_dependencies(distributed_test hitch_distributed_trailer_node)
# The two-process tests with DDS Security on: the tractor and trailer identities, plans encrypted.
gtest_discover_tests(distributed_test
  DISCOVERY_MODE PRE_TEST
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  TEST_FILTER "DistributedTwoProcessTest.*"
  TEST_SUFFIX .security_on
  PROPERTIES TIMEOUT 120 LABELS dds ENVIRONMENT HITCH_TEST_DDS_SECURITY=1)
