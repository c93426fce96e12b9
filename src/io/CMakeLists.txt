tipforge_add_module(io DEPS tipforge::core
                    PRIVATE_DEPS assimp::assimp yaml-cpp PkgConfig::LIBZIP nlohmann_json::nlohmann_json)
# yaml_fields.hpp (YAML field validation: "file:line: key: expected ..., got ...", did-you-mean) is
# private to tipforge: solid and plan reach it through tipforge::io_yaml_fields, in the build tree
# only (not installed; it shows yaml-cpp types, which public headers never do).
add_library(tipforge_io_yaml_fields INTERFACE)
add_library(tipforge::io_yaml_fields ALIAS tipforge_io_yaml_fields)
target_include_directories(tipforge_io_yaml_fields INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(tipforge_io_yaml_fields INTERFACE tipforge_io yaml-cpp)
