find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# troupe_perf: the per-frame runtime of performance animation: the pipeline,
# calibration and its poses, body frame, features, sensor layout/stream/smoothers, k-NN
# queries and back-ends, local models, temporal filter, pose smoother and
# loading a motion database. What a live performance needs, nothing more.
add_library(troupe_perf STATIC
  body_frame.cpp
  calibration.cpp
  features.cpp
  global_linear.cpp
  kcca_model.cpp
  knn_ann.cpp
  knn_hnsw.cpp
  knn_index.cpp
  knn_nanoflann.cpp
  knn_pca_kdtree.cpp
  knn_scan.cpp
  knn_blend_model.cpp
  local_linear_model.cpp
  local_model.cpp
  local_pca_model.cpp
  motion_database.cpp
  names.cpp
  pipeline.cpp
  sensor_layout.cpp
  pose_smoother.cpp
  sensor_smoother.cpp
  sensor_stream.cpp
  temporal_filter.cpp
  t_pose.cpp
)
target_include_directories(troupe_perf PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_perf PUBLIC troupe_motion PRIVATE troupe_warnings Eigen3::Eigen nlohmann_json::nlohmann_json)
# k-NN back-ends (knn_*.cpp): ANN is a library; nanoflann and hnswlib are header-only.
target_link_libraries(troupe_perf PRIVATE ann)

# troupe_perf_offline: what only builds, evaluates or tunes: building and
# saving motion databases, synthetic
# performances, the evaluation protocol, clip sampling and query timing for
# the experiments, the pipeline's speed table (bench). Depends on
# troupe_perf, never the reverse.
add_library(troupe_perf_offline STATIC
  bench.cpp
  clip_sampling.cpp
  database_build.cpp
  evaluation.cpp
  query_timing.cpp
  synthesis.cpp
  tracker_noise.cpp
)
target_link_libraries(troupe_perf_offline PUBLIC troupe_perf PRIVATE troupe_warnings nlohmann_json::nlohmann_json)
