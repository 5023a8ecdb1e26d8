# Tests of the `shadescan` command as a user runs it: real binary, real files, exit codes.
shadescan_add_tests(cli shadescan_pipeline shadescan_models shadescan_synth
  nlohmann_json::nlohmann_json)
