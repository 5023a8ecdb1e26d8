# Unit tests of the daemon library, and integration tests that run the built shadescand.
file(GLOB daemon_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${daemon_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(daemon_${name} ${src})
  target_include_directories(daemon_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(daemon_${name} PRIVATE
    SHADESCAN_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SHADESCAN_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(daemon_${name} PRIVATE shadescan_daemon opencv_imgcodecs opencv_imgproc
    GTest::gtest_main
    shadescan_warnings)
  # The integration tests run the binary: make sure it is built with them.
  add_dependencies(daemon_${name} shadescand)
  gtest_discover_tests(daemon_${name} PROPERTIES ${SHADESCAN_TEST_PROPERTIES}
    DISCOVERY_TIMEOUT 60)
endforeach()
