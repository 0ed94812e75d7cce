# hitch_hil_plant: the v1 HIL plant (paper eq. 1 with true slips, actuators, sensors).
hitch_add_library(hitch_hil_plant
  SOURCES paper_plant.cpp sensors.cpp
  DEPS hitch_model hitch_hil_scenario Eigen3::Eigen
  AGGREGATE)
