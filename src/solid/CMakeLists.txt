# CGAL is confined to cgal_solid.cpp (slow to compile: keep it in one translation unit). Mount
# templates are read with io's YAML field helpers (tipforge::io_yaml_fields; io does not use solid).
tipforge_add_module(solid DEPS tipforge::core PRIVATE_DEPS CGAL::CGAL tipforge::io_yaml_fields)
