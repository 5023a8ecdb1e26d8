# The daemon's configuration file: toml++ into validated structs (the pipeline's Params, the
# sources' options, the output formats the model writers know).
shadescan_library(shadescan_config
  HEADERS config.hpp
  SOURCES config.cpp
  PUBLIC shadescan_capture shadescan_pipeline shadescan_base
  PRIVATE shadescan_models shadescan_images tomlplusplus::tomlplusplus)
