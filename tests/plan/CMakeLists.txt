# Verification mode: gripper models, tips, the planner, collisions, plan/check reports and the
# plan / check commands (run through the built executable when it exists).
file(GLOB plan_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
tipforge_add_test(plan_test SOURCES ${plan_tests} DEPS tipforge::plan tipforge::pipeline nlohmann_json::nlohmann_json
                  PRIVATE_HEADERS plan)
if(TARGET plan_test AND TARGET tipforge)
  target_compile_definitions(plan_test PRIVATE TIPFORGE_EXECUTABLE="$<TARGET_FILE:tipforge>")
  add_dependencies(plan_test tipforge)
endif()
