# pipeline: the one per-ping loop every front end runs (CLI, desktop app, live module). Qt-free:
# core and io only (and the header-only JSON library for the options record).
pipescan_add_layer(pipeline DEPS pipescan::io nlohmann_json::nlohmann_json PRIVATE_DEPS tomlplusplus::tomlplusplus)
