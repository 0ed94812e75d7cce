# hitch_bench: every Google Benchmark of the project in one optimised binary. Each bench/*.cpp
# holds the benchmarks of one part; run `build/bin/hitch_bench --benchmark_filter=BM_X`.
# hitch_solver_samples: the paper scenario in closed loop with each solver's samples bracketed
# for callgrind (solver_samples/solver_samples.cpp; bench/solver_budgets.py runs and checks it).
add_executable(hitch_solver_samples solver_samples/solver_samples.cpp solver_samples/paper_closed_loop.cpp)
target_link_libraries(hitch_solver_samples PRIVATE hitch_warnings hitch_control_stack)
# Every symbol bound at start: lazy binding would put the dynamic linker's work into the
# first sample that calls a library function.
target_link_options(hitch_solver_samples PRIVATE -Wl,-z,now)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC bug 105593 (Eigen's AVX-512 reductions under -march=native), as in components/ocp, and
  # its array-bounds false positive on Eigen's unaligned AVX loads of 3-vectors.
  target_compile_options(hitch_solver_samples PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized -Wno-array-bounds)
endif()
file(GLOB hitch_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT hitch_bench_sources)
  return()
endif()
add_executable(hitch_bench ${hitch_bench_sources})
target_link_libraries(hitch_bench PRIVATE hitch_warnings hitch_all benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(hitch_bench PRIVATE HITCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
