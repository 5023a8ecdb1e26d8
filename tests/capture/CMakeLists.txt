file(GLOB capture_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${capture_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(capture_${name} ${src})
  # support.hpp is shared with the daemon tests.
  target_include_directories(capture_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../daemon
    ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(capture_${name} PRIVATE
    SHADESCAN_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SHADESCAN_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(capture_${name} PRIVATE shadescan_capture nlohmann_json::nlohmann_json
    opencv_imgcodecs opencv_imgproc opencv_videoio
    GTest::gtest_main shadescan_warnings)
  gtest_discover_tests(capture_${name} PROPERTIES ${SHADESCAN_TEST_PROPERTIES}
    DISCOVERY_TIMEOUT 60)
endforeach()
