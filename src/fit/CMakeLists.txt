# Fingertip surface fit (paper §IV, eq. 6–10); NLopt is confined to surface_fit.cpp.
tipforge_add_module(fit DEPS tipforge::core tipforge::geometry PRIVATE_DEPS NLopt::nlopt)
