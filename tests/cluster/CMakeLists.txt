file(GLOB cluster_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# sdp_bound_test.cpp checks the private semidefinite bound (src/cluster/sdp_bound.hpp) directly.
tipforge_add_test(cluster_test SOURCES ${cluster_tests} DEPS tipforge::cluster PRIVATE_HEADERS cluster)
