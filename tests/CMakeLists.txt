# One GoogleTest executable per tests/test_*.cpp. Files named test_it_*.cpp
# are integration tests on the real data in ../shared/data (label
# "integration"); all others are unit tests (label "unit", also run under
# the sanitizers).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TROUPE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
find_package(assimp QUIET)

# Each test links only the libraries of the modules it includes (directly or
# through the tests' own test_support*.h): an include of "crowd/x.h" links
# troupe_crowd, "perf/experiments/x.h" troupe_perf_experiments, and so on.
set(TROUPE_MODULE_LIBRARY_base troupe_base)
set(TROUPE_MODULE_LIBRARY_motion troupe_motion)
set(TROUPE_MODULE_LIBRARY_perf troupe_perf_offline)  # the runtime and what builds and evaluates
set(TROUPE_MODULE_LIBRARY_perf/experiments troupe_perf_experiments)
set(TROUPE_MODULE_LIBRARY_crowd troupe_crowd)
set(TROUPE_MODULE_LIBRARY_live troupe_live)
set(TROUPE_MODULE_LIBRARY_viz troupe_viz)
set(TROUPE_MODULE_LIBRARY_crowd_viz troupe_crowd_viz)
set(TROUPE_MODULE_LIBRARY_perf_viz troupe_perf_viz)
set(TROUPE_MODULE_LIBRARY_perf_live troupe_perf_live)
set(TROUPE_MODULE_LIBRARY_gui troupe_gui_core)  # the studio's logic, without a window
set(TROUPE_MODULE_LIBRARY_app troupe_app_lib)
function(troupe_test_libraries source out)
  file(STRINGS ${source} lines REGEX "^#include \"")
  foreach(line IN LISTS lines)
    if(line MATCHES "^#include \"(test_support[a-z_]*\\.h)\"")
      file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${CMAKE_MATCH_1} more REGEX "^#include \"")
      list(APPEND lines ${more})
    endif()
  endforeach()
  set(libraries troupe_base)
  foreach(line IN LISTS lines)
    set(module "")
    if(line MATCHES "^#include \"(perf/experiments)/")
      set(module ${CMAKE_MATCH_1})
    elseif(line MATCHES "^#include \"([a-z_]+)/")
      set(module ${CMAKE_MATCH_1})
    endif()
    if(module AND DEFINED TROUPE_MODULE_LIBRARY_${module})
      list(APPEND libraries ${TROUPE_MODULE_LIBRARY_${module}})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES libraries)
  set(${out} ${libraries} PARENT_SCOPE)
endfunction()

# What the unit tests need, to build alone (the sanitizer stage of
# scripts/test.sh runs only them): their executables, the fuzz replays and
# the troupe command some of them run.
add_custom_target(troupe_unit_tests)
add_dependencies(troupe_unit_tests troupe)

foreach(src IN LISTS TROUPE_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  troupe_test_libraries(${src} libraries)
  target_link_libraries(${name} PRIVATE ${libraries})
  target_link_libraries(${name} PRIVATE GTest::gtest_main troupe_warnings nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    TROUPE_TEST_DATA_DIR="${TROUPE_DEFAULT_DATA_DIR}"
    TROUPE_TEST_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TROUPE_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
    TROUPE_BINARY="$<TARGET_FILE:troupe>")
  if(NOT name STREQUAL "test_plot")  # the charts' test never runs the troupe command (test_support.h: run_troupe)
    add_dependencies(${name} troupe)
  endif()
  if(name MATCHES "assimp")
    target_link_libraries(${name} PRIVATE assimp::assimp)
  endif()
  if(name STREQUAL "test_plot" OR name STREQUAL "test_crowd_render" OR name STREQUAL "test_it_crowd_homography"
     OR name MATCHES "_gui$")
    target_link_libraries(${name} PRIVATE PkgConfig::CAIRO)  # decodes the PNGs it checks (test_support_png.h)
  endif()
  if(name MATCHES "^test_it_")
    set(label integration)
  else()
    set(label unit)
    add_dependencies(troupe_unit_tests ${name})
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endforeach()

# The module layering (scripts/check-layering.sh, docs/architecture.md): the
# tree keeps it, and the check fails on a tree with deliberate violations.
add_test(NAME layering.SourceTreeKeepsTheLayering
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR}/src)
add_test(NAME layering.CheckFailsOnAnIncludeAcrossAForbiddenEdge
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${CMAKE_CURRENT_SOURCE_DIR}/data/layering)
set_tests_properties(layering.CheckFailsOnAnIncludeAcrossAForbiddenEdge PROPERTIES WILL_FAIL TRUE)
add_test(NAME layering.CheckNamesTheFileLineAndEdge
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${CMAKE_CURRENT_SOURCE_DIR}/data/layering)
set_tests_properties(layering.CheckNamesTheFileLineAndEdge PROPERTIES
  PASS_REGULAR_EXPRESSION "perf/bad.cpp:2: perf may not include crowd.*viz/bad.h:3: viz may not include crowd")
set_tests_properties(layering.SourceTreeKeepsTheLayering layering.CheckFailsOnAnIncludeAcrossAForbiddenEdge
                     layering.CheckNamesTheFileLineAndEdge PROPERTIES LABELS unit)

# Every fuzz target (fuzz/) built with a plain main that replays its committed
# corpus and regression inputs once: the fuzzers' findings stay fixed in CI,
# under the sanitizers in the sanitizer build (label unit). Fuzzing itself is
# scripts/fuzz.sh, with clang's libFuzzer.
set(TROUPE_FUZZ_DIR ${PROJECT_SOURCE_DIR}/fuzz)
foreach(t bvh scene edit_ops ui_script view_script sensor_csv sensor_layout database trajectory osc live_maps)
  add_executable(fuzz_replay_${t} ${TROUPE_FUZZ_DIR}/fuzz_${t}.cpp ${TROUPE_FUZZ_DIR}/replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE troupe_gui_core troupe_crowd troupe_perf_offline troupe_perf_live troupe_live
                        troupe_motion troupe_base troupe_warnings)
  set(inputs ${TROUPE_FUZZ_DIR}/corpus/${t})
  if(EXISTS ${TROUPE_FUZZ_DIR}/regressions/${t})
    list(APPEND inputs ${TROUPE_FUZZ_DIR}/regressions/${t})
  endif()
  add_test(NAME fuzz_replay.${t} COMMAND fuzz_replay_${t} ${inputs})
  set_tests_properties(fuzz_replay.${t} PROPERTIES LABELS unit TIMEOUT 300)
  add_dependencies(troupe_unit_tests fuzz_replay_${t})
endforeach()
