# troupe_perf_viz: the pictures of the performance system, drawn with
# troupe_viz: the folder of `troupe perf eval --report` and the charts an
# experiment's spec describes, from its typed tables. May include base,
# motion, perf and viz; never crowd, gui or app.
add_library(troupe_perf_viz STATIC
  eval_report.cpp
  experiment_charts.cpp
)
target_include_directories(troupe_perf_viz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_perf_viz PUBLIC troupe_viz troupe_perf_offline troupe_perf_experiments
                      PRIVATE troupe_warnings fmt::fmt)
