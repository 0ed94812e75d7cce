# hitch_bench: every Google Benchmark of the project in one optimised binary. Each bench/*.cpp
# holds the benchmarks of one part; run `build/bin/hitch_bench --benchmark_filter=BM_X`.
file(GLOB hitch_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT hitch_bench_sources)
  return()
endif()
add_executable(hitch_bench ${hitch_bench_sources})
target_link_libraries(hitch_bench PRIVATE hitch_warnings hitch_all benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(hitch_bench PRIVATE HITCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
