# Exact clustering of contact areas (paper §III-B, Algorithm 1) and the elbow choice of K. GLPK
# solves the master LPs of the branch-and-price bound (types confined to master_lp.cpp).
tipforge_add_module(cluster DEPS tipforge::core PRIVATE_DEPS tipforge::lp GLPK::GLPK Threads::Threads)
