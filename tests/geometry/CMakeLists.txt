file(GLOB geometry_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(geometry_test SOURCES ${geometry_tests} DEPS tipforge::geometry)
