# hitch_nmhe: the paper's moving-horizon estimator (eq. 11) on the OCP solver of components/ocp.
hitch_add_library(hitch_nmhe
  SOURCES moving_horizon_estimator.cpp window_covariance.cpp measurement_screen.cpp nmhe_settings.cpp
          position_uncertainty.cpp
  DEPS hitch_ocp
  AGGREGATE)
# GCC 12 flags its own AVX-512 intrinsics as uninitialized when Eigen's reductions are inlined
# under -march=native (GCC bug 105593, fixed in GCC 13); as in components/ocp.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(hitch_nmhe_gcc12_flags -Wno-uninitialized -Wno-maybe-uninitialized)
  target_compile_options(hitch_nmhe PRIVATE ${hitch_nmhe_gcc12_flags})
endif()

hitch_add_test(nmhe_test
  SOURCES test/nmhe_estimation_test.cpp test/nmhe_bad_input_test.cpp test/nmhe_model_test.cpp
          test/nmhe_integrator_test.cpp
  DEPS hitch_nmhe hitch_test_support)
target_compile_options(nmhe_test PRIVATE ${hitch_nmhe_gcc12_flags})
