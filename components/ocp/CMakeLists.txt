# hitch_ocp (ocp helper): RK4 with sensitivities, the NLS optimal control problem, RTI and SQP.
# Header-only templates; each NMPC problem instantiates them once in components/nmpc/.
hitch_add_library(hitch_ocp HEADER_ONLY DEPS hitch_model Eigen3::Eigen AGGREGATE)

hitch_add_test(rk4_test
  SOURCES test/rk4_sensitivity_test.cpp
  DEPS hitch_ocp hitch_test_support)
