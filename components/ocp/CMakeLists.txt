# hitch_qp: the structured QP backends (one interior point method; Riccati and sparse LDL
# Newton solves) and the reader of the reference QPs. Tests in test/qp_*.
hitch_add_library(hitch_qp
  SOURCES ipm_core.cpp riccati_ipm_recursion.cpp riccati_ipm.cpp sparse_ldl_ipm_kkt.cpp
          sparse_ldl_ipm.cpp qp_json.cpp
  DEPS hitch_contracts Eigen3::Eigen SuiteSparse::ldl SuiteSparse::amd nlohmann_json::nlohmann_json
  AGGREGATE)
# GCC 12 flags its own AVX-512 intrinsics (_mm256_undefined_pd) as uninitialized when Eigen's
# 8-wide reductions are inlined under -march=native (GCC bug 105593, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(hitch_qp_gcc12_flags -Wno-uninitialized -Wno-maybe-uninitialized)
  target_compile_options(hitch_qp PRIVATE ${hitch_qp_gcc12_flags})
endif()

hitch_add_test(qp_test
  SOURCES test/qp_riccati_ipm_test.cpp test/qp_status_test.cpp test/qp_backend_agreement_test.cpp
          test/qp_reference_test.cpp test/small_cholesky_test.cpp test/transition_structure_test.cpp
  DEPS hitch_qp hitch_test_support)
target_compile_options(qp_test PRIVATE ${hitch_qp_gcc12_flags})

# hitch_ocp (ocp helper): RK4 with sensitivities, the NLS optimal control problem, RTI and SQP.
# Header-only templates; each NMPC problem instantiates them once in components/nmpc/.
hitch_add_library(hitch_ocp HEADER_ONLY DEPS hitch_model hitch_qp Eigen3::Eigen AGGREGATE)

hitch_add_test(rk4_test
  SOURCES test/rk4_sensitivity_test.cpp test/rk4_closed_form_test.cpp
  DEPS hitch_ocp hitch_test_support)
hitch_add_test(ocp_solver_test
  SOURCES test/ocp_solver_test.cpp
  DEPS hitch_ocp hitch_test_support nlohmann_json::nlohmann_json)
target_compile_options(ocp_solver_test PRIVATE ${hitch_qp_gcc12_flags} $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
