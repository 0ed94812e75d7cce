# hitch_vehicle_ports: the sample types on the vehicle graph's ports, and the configuration
# its components are built with.
hitch_add_library(hitch_vehicle_ports HEADER_ONLY DEPS hitch_gps hitch_ocp hitch_supervisor hitch_control_stack hitch_reference)
