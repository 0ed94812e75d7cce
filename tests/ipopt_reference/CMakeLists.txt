# The IPOPT cross-check: IPOPT is a test-only reference solver.
if(TARGET PkgConfig::IPOPT)
  add_library(hitch_ipopt_reference STATIC centralized_nlp.cpp nmhe_nlp.cpp)
  target_link_libraries(hitch_ipopt_reference PUBLIC hitch_warnings hitch_ocp PkgConfig::IPOPT)
  # GCC 12 flags its own AVX-512 intrinsics as uninitialized in Eigen's 11 x 11 products under
  # -march=native (GCC bug 105593, as in components/ocp).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(hitch_ipopt_reference PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()

  hitch_add_test(ipopt_reference_test
    SOURCES ipopt_solution_test.cpp sqp_agreement_test.cpp nmhe_agreement_test.cpp
    DEPS hitch_ipopt_reference hitch_nmpc hitch_nmhe)
else()
  message(WARNING "IPOPT not found: the IPOPT cross-check (tests/ipopt_reference) is not built")
endif()
