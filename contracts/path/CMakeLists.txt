# hitch_path: the path geometry the scenario drives, the reference tracks and the HIL's judge
# measures against (lines and arcs by arc length, the `paper` preset).
hitch_add_library(hitch_path
  SOURCES path.cpp paper_path.cpp
  AGGREGATE)

hitch_add_test(path_test
  SOURCES test/path_test.cpp
  DEPS hitch_path hitch_test_support)
