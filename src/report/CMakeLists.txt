# cairo draws every plot, map and mesh view (no hand-written image encoders). The review page reads
# the stage files (JSON via nlohmann-json, contact areas and STL solids via io) and evaluates the
# fitted surfaces with fit's BezierPatch, read through stage_files' design.json reader; it never
# depends on pipeline (pipeline uses report).
tipforge_add_module(report DEPS tipforge::core tipforge::io
                    PRIVATE_DEPS PkgConfig::CAIRO nlohmann_json::nlohmann_json tipforge::fit
                                 tipforge::geometry tipforge::stage_files)
