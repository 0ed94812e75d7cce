# The supervisor against the real estimator: crosses supervisor/ and components/, so it lives
# with the cross-part tests.
hitch_add_test(supervisor_estimator_test
  SOURCES prior_reset_test.cpp
  DEPS hitch_supervisor hitch_estimator hitch_test_support)
