# The one executable, `tipforge` (docs/architecture.md, "Data flow"): main.cpp plus one file per
# subcommand, each exposing add_<name>_command(CLI::App&, Context&) (declared in commands.hpp and
# called from main.cpp).
# The subcommands only parse flags and call library entry points.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tipforge ${cli_sources})
target_include_directories(tipforge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tipforge PRIVATE tipforge::pipeline tipforge::report tipforge::plan tipforge::io tipforge::geometry
                      tipforge::core CLI11::CLI11 nlohmann_json::nlohmann_json tipforge_warnings)
set_target_properties(tipforge PROPERTIES OUTPUT_NAME tipforge)
install(TARGETS tipforge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
