add_executable(shadescan
  main.cpp
  reconstruct_command.cpp
  synth_command.cpp
  devices_command.cpp
  eval_command.cpp
  render_command.cpp
)
target_link_libraries(shadescan PRIVATE shadescan_pipeline shadescan_images shadescan_models
  shadescan_eval shadescan_render shadescan_synth shadescan_camera shadescan_base
  CLI11::CLI11 nlohmann_json::nlohmann_json shadescan_warnings)
