# The one user-facing binary: `stereowalk <subcommand>`.
add_executable(stereowalk main.cpp cmd_render.cpp cmd_match.cpp cmd_evaluate.cpp engine_config.cpp)
target_link_libraries(stereowalk PRIVATE stereowalk_scene stereowalk_hls stereowalk_io stereowalk_eval
  stereowalk_regmap CLI11::CLI11 nlohmann_json::nlohmann_json opencv_calib3d opencv_core
  stereowalk_warnings)
