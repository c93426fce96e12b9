tipforge_add_module(pipeline
  DEPS tipforge::core tipforge::io tipforge::geometry tipforge::contact tipforge::cluster tipforge::fit tipforge::solid
       tipforge::stage_files tipforge::ros tipforge::print
  PRIVATE_DEPS nlohmann_json::nlohmann_json tipforge::report)
