# Exact clustering of contact areas (paper §III-B, Algorithm 1) and the elbow choice of K.
tipforge_add_module(cluster DEPS tipforge::core)
