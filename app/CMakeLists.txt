# Thin executables over the layers.
add_subdirectory(common)
add_subdirectory(pipescan)
add_subdirectory(pipescan-emulator)
add_subdirectory(pipescan-live)
add_subdirectory(pipescan-view)
