file(GLOB cluster_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(cluster_test SOURCES ${cluster_tests} DEPS tipforge::cluster)
