# troupe_crowd_viz: pictures of crowd scenes, drawn on troupe_viz's canvas.
add_library(troupe_crowd_viz STATIC
  frame.cpp
  marks.cpp
  render.cpp
  time_view.cpp
  top_view.cpp
)
target_include_directories(troupe_crowd_viz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_crowd_viz PUBLIC troupe_viz troupe_crowd PRIVATE troupe_warnings)
