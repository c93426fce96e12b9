# The print plate (3MF of every tip in print orientation) and slicing it with PrusaSlicer.
tipforge_add_module(print DEPS tipforge::core PRIVATE_DEPS tipforge::io)
