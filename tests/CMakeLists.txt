# Support shared by every test executable, then cross-part and end-to-end tests.
add_library(hitch_test_support STATIC support/allocation_counter.cpp)
target_link_libraries(hitch_test_support PUBLIC hitch_warnings)

hitch_add_child_folders()

hitch_add_test(allocation_counter_test
  SOURCES support/allocation_counter_test.cpp
  DEPS hitch_test_support)
