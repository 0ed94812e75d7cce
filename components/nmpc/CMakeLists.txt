# hitch_nmpc: the paper's four NMPC problems (centralized, cooperative tractor, independent
# trailer, decentralized) over hitch_ocp; one translation unit per problem instantiation.
hitch_add_library(hitch_nmpc
  SOURCES nmpc_config.cpp centralized_nmpc.cpp cooperative_tractor_nmpc.cpp trailer_nmpc.cpp
          tractor_nmpc.cpp decentralized_nmpc.cpp coupled_tractor_nmpc.cpp
          horizon_schedule.cpp
  DEPS hitch_ocp
  AGGREGATE)
# GCC 12 flags its own AVX-512 intrinsics as uninitialized (and masked loads as out of bounds) when Eigen's reductions are inlined
# under -march=native (GCC bug 105593, fixed in GCC 13); as in components/ocp.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(hitch_nmpc_gcc12_flags -Wno-uninitialized -Wno-maybe-uninitialized -Wno-array-bounds)
  target_compile_options(hitch_nmpc PRIVATE ${hitch_nmpc_gcc12_flags})
endif()

hitch_add_test(nmpc_test
  SOURCES test/nmpc_config_test.cpp test/nmpc_closed_loop_test.cpp test/coupled_tractor_nmpc_test.cpp
          test/horizon_schedule_test.cpp
  DEPS hitch_nmpc hitch_test_support)
target_compile_options(nmpc_test PRIVATE ${hitch_nmpc_gcc12_flags})
