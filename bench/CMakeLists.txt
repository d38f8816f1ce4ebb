# Benchmarks (Google Benchmark). Not tests: run them by hand, e.g.
#   build/release/bench/bench_bvh_parse [FOLDER]
find_package(benchmark QUIET)
find_package(assimp QUIET)
if(NOT benchmark_FOUND OR NOT assimp_FOUND)
  message(WARNING "bench_bvh_parse not built: needs Google Benchmark (libbenchmark-dev) and Assimp (libassimp-dev)")
  return()
endif()

# BVH parse throughput, troupe against Assimp, on mocap/bandai2.
add_executable(bench_bvh_parse bench_bvh_parse.cpp)
target_link_libraries(bench_bvh_parse PRIVATE troupe_motion assimp::assimp benchmark::benchmark troupe_warnings)
target_compile_definitions(bench_bvh_parse PRIVATE
  TROUPE_BENCH_BVH_DIR="${TROUPE_DEFAULT_DATA_DIR}/mocap/bandai2")
