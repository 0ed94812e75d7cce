# hitch_hil_plant: the HIL plant, the rich tractor-drawbar-trailer (TractorTrailerPlant, docs/pxi.md),
# and the state view the trace and the judge read (paper_plant.hpp).
hitch_add_library(hitch_hil_plant
  SOURCES rich_plant_config.cpp hydraulic_steering.cpp slip_field.cpp
          tractor_trailer_plant.cpp brush_tyre.cpp drawbar_dynamics.cpp
  DEPS hitch_hil_scenario Eigen3::Eigen
  AGGREGATE)

hitch_add_test(hil_rich_plant_test
  SOURCES test/tractor_trailer_plant_test.cpp test/hydraulic_steering_test.cpp test/slip_field_test.cpp test/normal_sampler_test.cpp
          test/drawbar_dynamics_test.cpp test/brush_tyre_test.cpp test/plant_reduction_test.cpp
  DEPS hitch_hil_plant hitch_test_support)
target_compile_definitions(hil_rich_plant_test PRIVATE HITCH_PLANT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
