file(GLOB fit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The fit's steps and the paper-mode constraint Jacobians are private (src/fit) but tested here.
tipforge_add_test(fit_test SOURCES ${fit_tests} DEPS tipforge::fit PRIVATE_HEADERS fit)
