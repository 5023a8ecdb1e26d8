# SHADESCAN_SANITIZED: tests of memory footprint and start-up time know a sanitizer runtime is
# there (ASan's quarantine holds freed memory; its start-up comes before any code of ours).
if(SHADESCAN_SANITIZE)
  add_compile_definitions(SHADESCAN_SANITIZED)
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

# Test data and binaries the tests find at run time. For add_test: ENVIRONMENT "${SHADESCAN_TEST_ENV}".
set(SHADESCAN_TEST_ENV
  "SHADESCAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "SHADESCAN_BINARY_DIR=${PROJECT_BINARY_DIR}")
# For gtest_discover_tests(... PROPERTIES ${SHADESCAN_TEST_PROPERTIES}): it splits a list value
# into separate properties, so each variable goes in a property of its own.
set(SHADESCAN_TEST_PROPERTIES
  ENVIRONMENT "SHADESCAN_BINARY_DIR=${PROJECT_BINARY_DIR}"
  ENVIRONMENT_MODIFICATION "SHADESCAN_SOURCE_DIR=set:${PROJECT_SOURCE_DIR}")

# One test executable per test_*.cpp of the calling folder, named <prefix>_<file>, linked to the
# libraries given; a test file named *_cli runs the `shadescan` binary, so it is built first.
function(shadescan_add_tests prefix)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    set(target ${prefix}_${name})
    add_executable(${target} ${src})
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main shadescan_warnings)
    if(name MATCHES "_cli")
      add_dependencies(${target} shadescan)
    endif()
    gtest_discover_tests(${target} PROPERTIES ${SHADESCAN_TEST_PROPERTIES} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

foreach(dir base pipeline io synth eval render capture camera fakev4l2 config daemon cli man)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
