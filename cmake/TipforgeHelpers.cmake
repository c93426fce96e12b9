# tipforge_add_module(<name> [DEPS <public deps>...] [PRIVATE_DEPS <private deps>...])
#
# One static library per module: src/<name>/*.cpp, public headers in include/tipforge/<name>/,
# private headers beside the sources. Third-party libraries that must not leak into our public
# headers (CGAL, assimp, NLopt, libccd, ...) go in PRIVATE_DEPS.
function(tipforge_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)
    message(STATUS "tipforge: module ${name} has no sources yet, skipped")
    return()
  endif()
  add_library(tipforge_${name} STATIC ${sources})
  add_library(tipforge::${name} ALIAS tipforge_${name})
  target_include_directories(tipforge_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tipforge_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} tipforge_warnings)
  set_target_properties(tipforge_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# tipforge_private_headers(<target> <module>...)
#
# The one way tests and benchmarks reach a module's private headers: src/<module> becomes an
# include folder of <target>, which then writes #include "name.hpp" (docs/contributing.md, "Tests").
function(tipforge_private_headers target)
  foreach(module ${ARGN})
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src/${module})
  endforeach()
endfunction()

# tipforge_add_test(<name> SOURCES <files>... DEPS <libs>... [PRIVATE_HEADERS <module>...])
#
# A GoogleTest executable registered with CTest. Tests find the project's source tree through
# TIPFORGE_SOURCE_DIR and the shared reference meshes through TIPFORGE_SHARED_DATA_DIR (they skip
# when that folder is absent; see tests/support/test_support.hpp). PRIVATE_HEADERS: see
# tipforge_private_headers().
function(tipforge_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_HEADERS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()
  endif()
  foreach(dep ${ARG_DEPS})
    if(NOT TARGET ${dep})
      message(STATUS "tipforge: test ${name} skipped, ${dep} not built yet")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} tipforge_test_support GTest::gtest_main
                        tipforge_warnings)
  tipforge_private_headers(${name} ${ARG_PRIVATE_HEADERS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120
                       PROPERTIES ENVIRONMENT "TIPFORGE_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

# tipforge_add_benchmark(<name> SOURCES <files>... DEPS <libs>... [PRIVATE_HEADERS <module>...])
function(tipforge_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_HEADERS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark_main tipforge_warnings)
  tipforge_private_headers(${name} ${ARG_PRIVATE_HEADERS})
endfunction()
