# hitch_hil_plant: the v1 HIL plant (paper eq. 1 with true slips, actuators, sensors) and the
# rich tractor-drawbar-trailer plant (TractorTrailerPlant, docs/pxi.md).
hitch_add_library(hitch_hil_plant
  SOURCES paper_plant.cpp sensors.cpp rich_plant_config.cpp hydraulic_steering.cpp slip_field.cpp
          tractor_trailer_plant.cpp
  DEPS hitch_model hitch_hil_scenario Eigen3::Eigen
  AGGREGATE)

hitch_add_test(hil_rich_plant_test
  SOURCES test/tractor_trailer_plant_test.cpp test/hydraulic_steering_test.cpp test/slip_field_test.cpp
  DEPS hitch_hil_plant hitch_test_support)
