file(GLOB fit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(fit_test SOURCES ${fit_tests} DEPS tipforge::fit)
if(TARGET fit_test)
  # The paper-mode constraint Jacobians are private (src/fit/fit_internal.hpp) but tested here.
  target_include_directories(fit_test PRIVATE ${PROJECT_SOURCE_DIR}/src/fit)
endif()
