find_package(GTest REQUIRED)
include(GoogleTest)

# Test data and binaries the tests find at run time.
set(SHADESCAN_TEST_ENV
  "SHADESCAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "SHADESCAN_BINARY_DIR=${PROJECT_BINARY_DIR}")

foreach(dir pipeline synth capture camera fakev4l2 config daemon cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
