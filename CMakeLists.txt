cmake_minimum_required(VERSION 3.25)
project(troupe VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TROUPE_WERROR "Treat compiler warnings as errors" OFF)
option(TROUPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TROUPE_BUILD_TESTS "Build the tests" ON)
option(TROUPE_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets for every reader (fuzz/, scripts/fuzz.sh); clang only.
# Builds the libraries and the readers' GUI core, not the CLI or the studio window.
option(TROUPE_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings for troupe's own targets only (not for imported headers).
add_library(troupe_warnings INTERFACE)
target_compile_options(troupe_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string
# concatenation at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(troupe_warnings INTERFACE -Wno-restrict)
endif()
if(TROUPE_WERROR)
  target_compile_options(troupe_warnings INTERFACE -Werror)
endif()

if(TROUPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(TROUPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TROUPE_FUZZ needs clang (libFuzzer); use the preset 'fuzz'")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# The project root and the default data folder beside it (DESIGN.md: ../shared/data).
set(TROUPE_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Data folder used when neither --data nor TROUPE_DATA is given")

add_subdirectory(src/base)
add_subdirectory(src/motion)
add_subdirectory(src/crowd)
add_subdirectory(src/viz)
add_subdirectory(src/crowd_viz)
add_subdirectory(src/live)
add_subdirectory(src/perf)
add_subdirectory(src/perf/experiments)
add_subdirectory(src/perf_live)
add_subdirectory(src/perf_viz)
add_subdirectory(src/gui)
if(TROUPE_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(src/app)
endif()

if(TROUPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TROUPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
