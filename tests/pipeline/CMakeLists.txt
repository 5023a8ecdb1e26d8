# One test executable per file, so that a stage's tests build and run on their own.
file(GLOB pipeline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${pipeline_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(pipeline_${name} ${src})
  target_link_libraries(pipeline_${name} PRIVATE shadescan_pipeline GTest::gtest_main
    shadescan_warnings)
  # End-to-end tests render their scenes with the synth library.
  if(name MATCHES "end_to_end")
    target_link_libraries(pipeline_${name} PRIVATE shadescan_synth)
  endif()
  gtest_discover_tests(pipeline_${name} PROPERTIES ${SHADESCAN_TEST_PROPERTIES}
    DISCOVERY_TIMEOUT 60)
endforeach()
