tipforge_add_module(core DEPS Eigen3::Eigen Threads::Threads)
target_compile_definitions(tipforge_core PRIVATE
  TIPFORGE_VERSION="${PROJECT_VERSION}"
  TIPFORGE_SOURCE_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates"
  TIPFORGE_INSTALL_TEMPLATES_DIR="${TIPFORGE_INSTALL_TEMPLATES_DIR}")
