tipforge_add_test(core_test SOURCES mesh_test.cpp mesh_report_test.cpp atomic_file_test.cpp rigid_transform_test.cpp
                  DEPS tipforge::core)
