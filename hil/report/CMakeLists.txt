# hitch_hil_report: PNG plots of a HIL run (plot_run.py under HITCH_PYTHON) and path.csv.
hitch_add_library(hitch_hil_report
  SOURCES plots.cpp path_csv.cpp
  DEPS hitch_path
  AGGREGATE)
target_compile_definitions(hitch_hil_report PRIVATE
  HITCH_REPORT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  HITCH_REPORT_PYTHON="${HITCH_PYTHON}")

hitch_add_test(hil_report_test
  SOURCES test/plots_test.cpp
  DEPS hitch_hil_report)
