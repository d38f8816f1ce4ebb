# The thesis's chapter-3 experiments as data (specs), their one driver and
# the typed table with its CSV, JSON and terminal renderers. The charts are
# described here and drawn by src/perf_viz (no drawing library here).
add_library(troupe_perf_experiments STATIC
  driver.cpp
  experiments.cpp
  finding_text.cpp
  sensor_subsets.cpp
  spec_bases.cpp
  spec_baselines.cpp
  spec_db_size.cpp
  spec_features.cpp
  spec_kernels.cpp
  spec_sensors.cpp
  spec_sparse_db.cpp
  table.cpp
)
target_include_directories(troupe_perf_experiments PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_perf_experiments PUBLIC troupe_perf_offline troupe_motion nlohmann_json::nlohmann_json
                      PRIVATE troupe_warnings fmt::fmt)
