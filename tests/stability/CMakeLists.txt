# Grasp stability: analytic pull tests (box, V-groove, cage), symmetry, determinism, and the
# bundled design on the YCB objects (skipped without ../shared/data).
file(GLOB stability_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(stability_test SOURCES ${stability_tests} DEPS tipforge::stability)
