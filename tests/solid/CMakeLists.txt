file(GLOB solid_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(solid_test SOURCES ${solid_tests} DEPS tipforge::solid tipforge::io)
