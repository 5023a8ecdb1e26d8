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

foreach(dir pipeline synth capture camera fakev4l2 config daemon cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
