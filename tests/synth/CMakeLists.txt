# One test executable per file, as in tests/pipeline; all labelled "synth" (ctest -L synth).
file(GLOB synth_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${synth_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(synth_${name} ${src})
  target_link_libraries(synth_${name} PRIVATE shadescan_synth opencv_imgcodecs opencv_imgproc
    GTest::gtest_main shadescan_warnings)
  target_include_directories(synth_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(synth_${name} PROPERTIES ${SHADESCAN_TEST_PROPERTIES}
    LABELS synth DISCOVERY_TIMEOUT 60)
endforeach()
# The CLI test runs the built binary: build it first.
if(TARGET shadescan AND TARGET synth_test_synth_cli)
  add_dependencies(synth_test_synth_cli shadescan)
endif()
