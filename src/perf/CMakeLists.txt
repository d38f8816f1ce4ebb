find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(troupe_perf STATIC
  body_frame.cpp
  calibration.cpp
  clip_sampling.cpp
  evaluation.cpp
  features.cpp
  global_linear.cpp
  kcca_model.cpp
  knn_backends.cpp
  knn_index.cpp
  knn_blend_model.cpp
  local_linear_model.cpp
  local_model.cpp
  local_pca_model.cpp
  motion_database.cpp
  pipeline.cpp
  query_timing.cpp
  sensor_layout.cpp
  pose_smoother.cpp
  sensor_smoother.cpp
  sensor_stream.cpp
  synthesis.cpp
  t_pose.cpp
  temporal_filter.cpp
)
target_include_directories(troupe_perf PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_perf PUBLIC troupe_motion PRIVATE troupe_warnings Eigen3::Eigen nlohmann_json::nlohmann_json)
# k-NN back-ends (knn_backends.cpp): ANN is a library; nanoflann and hnswlib are header-only.
target_link_libraries(troupe_perf PRIVATE ann)
