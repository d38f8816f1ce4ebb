add_library(troupe_crowd STATIC
  import.cpp
  obsmat.cpp
  scene.cpp
  scene_json.cpp
)
target_include_directories(troupe_crowd PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_crowd PUBLIC troupe_motion PRIVATE troupe_warnings nlohmann_json::nlohmann_json)
