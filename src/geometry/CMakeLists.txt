# CGAL is confined to aabb_tree.cpp (slow to compile: keep it in few translation units).
tipforge_add_module(geometry DEPS tipforge::core PRIVATE_DEPS CGAL::CGAL nanoflann::nanoflann)
