# GLPK support shared by the modules that solve linear programs (cluster, stability); GLPK types
# stay in the .cpp files.
tipforge_add_module(lp DEPS tipforge::core PRIVATE_DEPS GLPK::GLPK)
