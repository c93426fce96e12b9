# The stage files' schemas (clusters.json, design.json, solids.json): one reader and one writer of
# each, over our own types, for the pipeline, the report and the CLI. Below report and pipeline.
tipforge_add_module(stage_files DEPS tipforge::core tipforge::cluster tipforge::contact tipforge::fit tipforge::solid
                    PRIVATE_DEPS nlohmann_json::nlohmann_json)
