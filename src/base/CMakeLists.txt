# troupe_base: the layer under every module (errors, file and binary I/O,
# the strict JSON reader, text helpers, statistics, the clock, colour, Vec2).
# Depends on nothing of troupe's; see docs/architecture.md.
add_library(troupe_base STATIC
  binary_io.cpp
  checksum.cpp
  file_io.cpp
  json_read.cpp
  stats.cpp
  text.cpp
)
target_include_directories(troupe_base PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_base PUBLIC nlohmann_json::nlohmann_json PRIVATE troupe_warnings)
