# CGAL is confined to cgal_solid.cpp (slow to compile: keep it in one translation unit).
tipforge_add_module(solid DEPS tipforge::core PRIVATE_DEPS CGAL::CGAL yaml-cpp)
