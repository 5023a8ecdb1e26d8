add_executable(config_test_config test_config.cpp)
target_compile_definitions(config_test_config PRIVATE SHADESCAN_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(config_test_config PRIVATE shadescan_config opencv_imgcodecs GTest::gtest_main
  shadescan_warnings)
gtest_discover_tests(config_test_config PROPERTIES ${SHADESCAN_TEST_PROPERTIES}
  DISCOVERY_TIMEOUT 60)
