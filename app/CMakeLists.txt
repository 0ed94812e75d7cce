# The composition layer: what wires components into processes (the vehicle graph, the
# operator station, the distributed controllers, the demo). Nothing below app/ includes it.
hitch_add_child_folders()
