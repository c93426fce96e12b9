# cairo draws every plot and map (no hand-written image encoders).
tipforge_add_module(report DEPS tipforge::core PRIVATE_DEPS PkgConfig::CAIRO)
