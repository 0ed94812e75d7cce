# The IPOPT cross-check: IPOPT is a test-only reference solver.
if(TARGET PkgConfig::IPOPT)
  add_library(hitch_ipopt_reference STATIC centralized_nlp.cpp)
  target_link_libraries(hitch_ipopt_reference PUBLIC hitch_warnings hitch_ocp PkgConfig::IPOPT)

  hitch_add_test(ipopt_reference_test
    SOURCES ipopt_solution_test.cpp sqp_agreement_test.cpp
    DEPS hitch_ipopt_reference hitch_nmpc)
else()
  message(WARNING "IPOPT not found: the IPOPT cross-check (tests/ipopt_reference) is not built")
endif()
