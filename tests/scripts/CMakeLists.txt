# The repository's own checks, run on small trees that break their rules.
add_test(NAME scripts.check_includes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_test.py)
set_tests_properties(scripts.check_includes PROPERTIES TIMEOUT 60)
