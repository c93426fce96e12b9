# End-to-end tests of the tipforge executable: they run it in a fresh folder and check exit codes,
# stdout (JSON) and stderr.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET tipforge)
  tipforge_add_test(cli_test SOURCES ${cli_tests} DEPS tipforge::geometry nlohmann_json::nlohmann_json)
  if(TARGET cli_test)
    target_compile_definitions(cli_test PRIVATE TIPFORGE_EXECUTABLE="$<TARGET_FILE:tipforge>")
    add_dependencies(cli_test tipforge)
  endif()
else()
  message(STATUS "tipforge: cli_test skipped, the tipforge executable is not built")
endif()
