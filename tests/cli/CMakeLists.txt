# Tests of the `shadescan` command as a user runs it: real binary, real files, exit codes.
add_executable(cli_test_reconstruct test_reconstruct_cli.cpp)
target_include_directories(cli_test_reconstruct PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cli_test_reconstruct PRIVATE shadescan_pipeline shadescan_synth
  nlohmann_json::nlohmann_json GTest::gtest_main shadescan_warnings)
add_dependencies(cli_test_reconstruct shadescan)
gtest_discover_tests(cli_test_reconstruct PROPERTIES ${SHADESCAN_TEST_PROPERTIES}
  DISCOVERY_TIMEOUT 60)
