add_library(troupe_motion STATIC
  bvh_reader.cpp
  bvh_writer.cpp
  checksum.cpp
  clip.cpp
  clip_stats.cpp
  data_folder.cpp
  euler.cpp
  file_io.cpp
  fk.cpp
  limb_ik.cpp
  mirror.cpp
  quat.cpp
  resample.cpp
  skeleton.cpp
  text.cpp
)
target_include_directories(troupe_motion PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_motion PRIVATE troupe_warnings)
target_compile_definitions(troupe_motion PRIVATE
  TROUPE_DEFAULT_DATA_DIR="${TROUPE_DEFAULT_DATA_DIR}")
