add_library(troupe_app_lib STATIC
  perf_cli.cpp
)
target_include_directories(troupe_app_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
# perf_cli.cpp (progress_line, the shared perf options) is in the library so
# that the tests can use it; it registers CLI11 options.
target_link_libraries(troupe_app_lib PUBLIC troupe_motion troupe_perf_offline troupe_perf_experiments troupe_crowd
                      PRIVATE troupe_warnings CLI11::CLI11 fmt::fmt)
target_compile_definitions(troupe_app_lib PRIVATE TROUPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the default split

add_executable(troupe
  main.cpp
  cmd_convert.cpp
  cmd_crowd.cpp
  cmd_crowd_bench.cpp
  cmd_crowd_clips.cpp
  crowd_clip_options.cpp
  cmd_crowd_edit.cpp
  cmd_crowd_export.cpp
  cmd_crowd_generate.cpp
  cmd_crowd_render.cpp
  cmd_data.cpp
  cmd_edit.cpp
  cmd_info.cpp
  cmd_perf.cpp
  cmd_perf_bench.cpp
  cmd_perf_bench_live.cpp
  cmd_perf_live.cpp
  cmd_perf_run.cpp
  cmd_perf_send.cpp
  cmd_perf_experiment.cpp
  cmd_view.cpp
)
target_compile_definitions(troupe PRIVATE TROUPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(troupe PRIVATE troupe_app_lib troupe_crowd_viz troupe_perf_viz troupe_gui troupe_perf_experiments troupe_perf_offline
                      troupe_perf_live
                      troupe_motion fmt::fmt
                      nlohmann_json::nlohmann_json CLI11::CLI11 troupe_warnings)
