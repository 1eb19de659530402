# Thin executables over the layers.
add_subdirectory(pipescan)
