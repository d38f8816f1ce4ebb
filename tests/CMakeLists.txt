# One GoogleTest executable per tests/test_*.cpp. Files named test_it_*.cpp
# are integration tests on the real data in ../shared/data (label
# "integration"); all others are unit tests (label "unit", also run under
# the sanitizers).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TROUPE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
find_package(assimp QUIET)

foreach(src IN LISTS TROUPE_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # The picture tests link the drawing libraries alone; every other test the app's library and what is under it
  # (with the performance system's pictures).
  if(name STREQUAL "test_plot")
    target_link_libraries(${name} PRIVATE troupe_viz)
  elseif(name STREQUAL "test_crowd_render")
    target_link_libraries(${name} PRIVATE troupe_crowd_viz troupe_crowd)
  else()
    target_link_libraries(${name} PRIVATE troupe_app_lib troupe_perf_viz troupe_perf_offline troupe_crowd troupe_motion)
  endif()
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
  if(name MATCHES "sdp")
    # CSDP (Debian libsdp-dev, <csdp/declarations.h>) and the LAPACK/BLAS it is built on.
    find_library(CSDP_LIBRARY sdp REQUIRED)
    target_link_libraries(${name} PRIVATE ${CSDP_LIBRARY} lapack blas m)
  endif()
  if(name MATCHES "editor|ui_script|viewer|bodies")
    target_link_libraries(${name} PRIVATE troupe_gui_core)  # the GUI's logic, without a window
  endif()
  if(name STREQUAL "test_plot" OR name STREQUAL "test_crowd_render" OR name MATCHES "_gui$")
    target_link_libraries(${name} PRIVATE PkgConfig::CAIRO)  # decodes the PNGs it checks (test_support_png.h)
  endif()
  if(name MATCHES "^test_it_")
    set(label integration)
  else()
    set(label unit)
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
