# Verification mode (paper §V): gripper models, the hierarchical grasp planner, collision checks
# (libccd, confined to collision.cpp) and the plan / check reports. No CGAL header here: the AABB
# tree comes from tipforge::geometry.
find_package(ccd REQUIRED)
tipforge_add_module(plan DEPS tipforge::core tipforge::geometry tipforge::contact tipforge::fit tipforge::solid tipforge::stability
                    tipforge::io PRIVATE_DEPS ccd tipforge::io_yaml_fields nlohmann_json::nlohmann_json)
