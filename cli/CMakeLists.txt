# shadescan: a small executable that loads one module per subcommand (main.cpp says why). Each
# module links only what its subcommand needs.
add_library(shadescan_cli_common STATIC run_subcommand.cpp)
target_link_libraries(shadescan_cli_common PUBLIC shadescan_base CLI11::CLI11 shadescan_warnings)

function(shadescan_command name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target shadescan_command_${name})
  add_library(${target} MODULE command_entry.cpp ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME shadescan_${name} PREFIX ""
    CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(${target} PRIVATE SHADESCAN_ADD_COMMAND=add_${name}_command)
  target_link_libraries(${target} PRIVATE shadescan_cli_common ${ARG_LIBS})
  install(TARGETS ${target} LIBRARY DESTINATION lib/shadescan)  # base/module.hpp
  add_dependencies(shadescan ${target})
endfunction()

add_executable(shadescan main.cpp)
target_link_libraries(shadescan PRIVATE shadescan_base CLI11::CLI11 shadescan_warnings)
target_compile_definitions(shadescan PRIVATE
  SHADESCAN_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SHADESCAN_MODULE_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
include(GNUInstallDirs)
install(TARGETS shadescan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

shadescan_command(reconstruct SOURCES reconstruct_command.cpp
  LIBS shadescan_pipeline shadescan_images shadescan_models nlohmann_json::nlohmann_json)
shadescan_command(synth SOURCES synth_command.cpp LIBS shadescan_synth)
shadescan_command(eval SOURCES eval_command.cpp
  LIBS shadescan_eval shadescan_synth shadescan_render shadescan_models shadescan_images
       shadescan_pipeline)
shadescan_command(render SOURCES render_command.cpp
  LIBS shadescan_render shadescan_models shadescan_images)
shadescan_command(devices SOURCES devices_command.cpp LIBS shadescan_camera)
shadescan_command(grab SOURCES grab_command.cpp
  LIBS shadescan_config shadescan_camera shadescan_capture shadescan_images)
