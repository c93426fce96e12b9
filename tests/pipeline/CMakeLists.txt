file(GLOB pipeline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(pipeline_test SOURCES ${pipeline_tests} DEPS tipforge::pipeline nlohmann_json::nlohmann_json)
