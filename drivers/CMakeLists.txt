# Hardware abstraction: interfaces, Linux backends, simulated backends and device emulators.
# Includes nothing of ours above it (not model/).
glider_layer_library(glider_drivers LINKS Threads::Threads glider_libi2c glider_libgps)
