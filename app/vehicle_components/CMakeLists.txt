# hitch_vehicle_components: the vehicle graph's component types under their deployment names.
hitch_add_library(hitch_vehicle_components
  SOURCES vehicle_components.cpp graph_replay.cpp controller_restarter.cpp
  DEPS hitch_gps_receiver hitch_can_sensor_input hitch_actuator_output hitch_lowlevel_component hitch_estimator
       hitch_reference_component hitch_controllers hitch_vehicle_supervisor hitch_safe_stop hitch_runtime
  AGGREGATE)
