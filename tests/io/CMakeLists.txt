file(GLOB io_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(io_test SOURCES ${io_tests} DEPS tipforge::io tipforge::io_yaml_fields tipforge::geometry
                  PkgConfig::LIBZIP)
