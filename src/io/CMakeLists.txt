tipforge_add_module(io DEPS tipforge::core
                    PRIVATE_DEPS assimp::assimp yaml-cpp PkgConfig::LIBZIP)
