# Only for a checkout whose top-level CMakeLists.txt does not yet add tests/fuzz: scripts/fuzz
# passes this file as CMAKE_PROJECT_INCLUDE, and it includes tests/fuzz/CMakeLists.txt once the
# top-level file has defined every library (a deferred call may not add a subdirectory). Delete
# it once the top-level file has the SHADESCAN_FUZZ lines.
option(SHADESCAN_FUZZ "build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(SHADESCAN_FUZZ)
  # A deferred call's arguments are evaluated when it runs: name the file through a variable.
  set(SHADESCAN_FUZZ_LISTS "${CMAKE_CURRENT_LIST_DIR}/CMakeLists.txt")
  cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL include "${SHADESCAN_FUZZ_LISTS}")
endif()
