add_executable(shadescan
  main.cpp
  reconstruct_command.cpp
  synth_command.cpp
  devices_command.cpp
  eval_command.cpp
  render_command.cpp
)
target_include_directories(shadescan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadescan PRIVATE shadescan_pipeline shadescan_eval shadescan_render
  CLI11::CLI11 nlohmann_json::nlohmann_json shadescan_warnings)
foreach(lib shadescan_synth shadescan_capture shadescan_camera)
  if(TARGET ${lib})
    target_link_libraries(shadescan PRIVATE ${lib})
  endif()
endforeach()
