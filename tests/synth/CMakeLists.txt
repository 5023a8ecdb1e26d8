# One test executable per file, as in tests/pipeline; all labelled "synth" (ctest -L synth).
# gtest_discover_tests flattens a list-valued property, so ENVIRONMENT "A=1;B=2" would reach the
# tests as A=1 only. One variable each in ENVIRONMENT and ENVIRONMENT_MODIFICATION survives.
list(GET SHADESCAN_TEST_ENV 0 synth_env_first)
list(GET SHADESCAN_TEST_ENV 1 synth_env_second)
string(REGEX REPLACE "^([^=]+)=" "\\1=set:" synth_env_second "${synth_env_second}")
file(GLOB synth_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${synth_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(synth_${name} ${src})
  target_link_libraries(synth_${name} PRIVATE shadescan_synth GTest::gtest_main shadescan_warnings)
  gtest_discover_tests(synth_${name} PROPERTIES ENVIRONMENT "${synth_env_first}"
    ENVIRONMENT_MODIFICATION "${synth_env_second}"
    LABELS synth DISCOVERY_TIMEOUT 60)
endforeach()
# The CLI test runs the built binary: build it first.
if(TARGET shadescan AND TARGET synth_test_synth_cli)
  add_dependencies(synth_test_synth_cli shadescan)
endif()
