tipforge_add_module(pipeline
  DEPS tipforge::core tipforge::io tipforge::geometry tipforge::contact tipforge::cluster
  PRIVATE_DEPS nlohmann_json::nlohmann_json tipforge::report)
