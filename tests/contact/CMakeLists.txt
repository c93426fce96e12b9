file(GLOB contact_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The Baxter example test also clusters the areas: it needs the cluster module.
if(TARGET tipforge::cluster)
  tipforge_add_test(contact_test SOURCES ${contact_tests} DEPS tipforge::contact tipforge::cluster tipforge::io
                    PRIVATE_HEADERS contact)
else()
  list(FILTER contact_tests EXCLUDE REGEX "baxter_example_test\\.cpp$")
  tipforge_add_test(contact_test SOURCES ${contact_tests} DEPS tipforge::contact tipforge::io PRIVATE_HEADERS contact)
endif()
