# Benchmarks (Google Benchmark). Not tests: run them by hand, e.g.
#   build/release/bench/bench_bvh_parse [FOLDER]
find_package(benchmark QUIET)
find_package(assimp QUIET)
if(NOT benchmark_FOUND)
  message(WARNING "benchmarks not built: they need Google Benchmark (libbenchmark-dev)")
  return()
endif()

# BVH parse throughput, troupe against Assimp, on mocap/bandai2.
if(assimp_FOUND)
  add_executable(bench_bvh_parse bench_bvh_parse.cpp)
  target_link_libraries(bench_bvh_parse PRIVATE troupe_motion assimp::assimp benchmark::benchmark troupe_warnings)
  target_compile_definitions(bench_bvh_parse PRIVATE
    TROUPE_BENCH_BVH_DIR="${TROUPE_DEFAULT_DATA_DIR}/mocap/bandai2")
else()
  message(WARNING "bench_bvh_parse not built: it needs Assimp (libassimp-dev)")
endif()

# Per-frame cost of limb IK (place_root + 4 limbs) and the temporal filter on
# the real skeleton (mocap/bandai1 walk clip).
add_executable(bench_ik_filter bench_ik_filter.cpp)
target_link_libraries(bench_ik_filter PRIVATE benchmark::benchmark troupe_perf troupe_motion troupe_warnings)
target_compile_definitions(bench_ik_filter PRIVATE
  TROUPE_BENCH_DATA_DIR="${TROUPE_DEFAULT_DATA_DIR}")

# k-NN back-ends (src/perf/knn_*.cpp): build, serialise, restore, query time
# and recall@8 against the exact scan, one table. A plain timing program:
#   build/release/bench/bench_knn [FEATURES.bin] [--queries Q] [--backends a,b]
add_executable(bench_knn bench_knn.cpp)
target_link_libraries(bench_knn PRIVATE troupe_perf troupe_warnings)

# Online local models (src/perf/*_model.cpp): fit + predict per frame at the
# pipeline's shape (m = 16, dx = 35, dy = 88), per model.
#   build/release/bench/bench_local_models
add_executable(bench_local_models bench_local_models.cpp)
target_link_libraries(bench_local_models PRIVATE benchmark::benchmark troupe_perf troupe_warnings)
