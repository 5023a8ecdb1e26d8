# The daemon's configuration file: toml++ into validated structs.
add_library(shadescan_config config.cpp)
target_include_directories(shadescan_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadescan_config
  PUBLIC shadescan_pipeline
  PRIVATE tomlplusplus::tomlplusplus shadescan_warnings)
