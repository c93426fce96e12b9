# Grasp stability (paper §VI-B.2, Figs. 12–14; docs/stability.md): the quasi-static pull test as
# linear programs solved by GLPK (libglpk-dev), whose types stay in lp.cpp.
tipforge_add_module(stability DEPS tipforge::core tipforge::geometry PRIVATE_DEPS tipforge::lp GLPK::GLPK Threads::Threads)
