# The repository's own checks and measuring scripts, on small inputs that break their rules.
add_test(NAME scripts.check_includes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_test.py)
set_tests_properties(scripts.check_includes PROPERTIES TIMEOUT 60)
add_test(NAME scripts.solver_budgets COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/solver_budgets_test.py)
set_tests_properties(scripts.solver_budgets PROPERTIES TIMEOUT 60)
