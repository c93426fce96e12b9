file(GLOB ros_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(ros_test SOURCES ${ros_tests} DEPS tipforge::ros tipforge::geometry)
