file(GLOB solid_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The sunken pad's geometry helpers are private (src/solid) but tested here.
tipforge_add_test(solid_test SOURCES ${solid_tests} DEPS tipforge::solid tipforge::io PRIVATE_HEADERS solid)
