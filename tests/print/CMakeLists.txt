# The print plate (3MF of every tip in print orientation) and slicing it with PrusaSlicer; plate_cli_test.cpp runs
# `tipforge design/solid --plate --gcode` through the built executable, when it is built.
file(GLOB print_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM print_tests ${CMAKE_CURRENT_SOURCE_DIR}/plate_cli_test.cpp)
tipforge_add_test(print_test SOURCES ${print_tests} DEPS tipforge::print tipforge::geometry tipforge::io
                  PkgConfig::LIBZIP)
if(TARGET tipforge)
  tipforge_add_test(plate_cli_test SOURCES plate_cli_test.cpp DEPS tipforge::io nlohmann_json::nlohmann_json)
  if(TARGET plate_cli_test)
    target_compile_definitions(plate_cli_test PRIVATE TIPFORGE_EXECUTABLE="$<TARGET_FILE:tipforge>")
    add_dependencies(plate_cli_test tipforge)
  endif()
endif()
