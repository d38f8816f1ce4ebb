# cairo draws the pictures. GLOBAL so that the tests can decode the PNGs with
# it too. PUBLIC: the canvas headers (canvas.h, text.h, ...) include cairo.h,
# and the crowd pictures (src/crowd_viz) draw with them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

add_library(troupe_viz STATIC
  axes.cpp
  bar_chart.cpp
  canvas.cpp
  figure_strip.cpp
  legend.cpp
  line_chart.cpp
  skeleton.cpp
  style.cpp
  text.cpp
)
target_include_directories(troupe_viz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_viz PUBLIC troupe_motion PkgConfig::CAIRO PRIVATE troupe_warnings)
