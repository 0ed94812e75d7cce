# hitch_model: the paper's kinematic tractor-trailer model (eq. 1) and its subsystem views.
hitch_add_library(hitch_model HEADER_ONLY DEPS Eigen3::Eigen AGGREGATE)

hitch_add_test(model_test
  SOURCES test/model_jacobian_test.cpp test/model_kinematics_test.cpp test/coupled_tractor_model_test.cpp
  DEPS hitch_model)
