# ROS descriptions of printed tips (URDF, xacro) and ROS names of poses; std, Eigen and core only.
tipforge_add_module(ros DEPS tipforge::core)
