cmake_minimum_required(VERSION 3.20)
project(tipforge VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Printable robot fingertips from contact primitives")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TIPFORGE_WERROR "Treat warnings in tipforge's own code as errors" ON)
option(TIPFORGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TIPFORGE_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
option(TIPFORGE_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz with ASan and UBSan (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
include(cmake/TipforgeHelpers.cmake)

# Every dependency comes from a Debian package (see README.md, "Dependencies").
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(CGAL REQUIRED)
find_package(NLopt REQUIRED)
find_package(assimp REQUIRED)
find_package(ccd REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
# Prepended: CGAL puts its own FindGLPK.cmake (no imported target) on the module path first.
list(PREPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
find_package(GLPK REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

add_library(tipforge_warnings INTERFACE)
target_compile_options(tipforge_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor $<$<BOOL:${TIPFORGE_WERROR}>:-Werror>)

if(TIPFORGE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TIPFORGE_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Every library is instrumented for coverage and checked by ASan and UBSan; only the fuzz
  # executables link libFuzzer's driver (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Install location of templates/, relative to the prefix; find_templates_dir (src/core/version.cpp)
# looks there next to the executable, then in the source tree.
set(TIPFORGE_INSTALL_TEMPLATES_DIR "${CMAKE_INSTALL_DATADIR}/tipforge/templates")

add_subdirectory(src)

if(TIPFORGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
elseif(TIPFORGE_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

install(DIRECTORY templates/ DESTINATION ${TIPFORGE_INSTALL_TEMPLATES_DIR})
