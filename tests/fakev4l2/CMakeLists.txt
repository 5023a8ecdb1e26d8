# libfakev4l2.so: the LD_PRELOAD fake UVC camera (see fakev4l2.cpp), and tests that drive it
# with the real v4l2-ctl, v4l2-compliance and libcamera's cam.
find_package(Threads REQUIRED)
add_library(fakev4l2 SHARED
  fakev4l2.cpp
  fake_config.cpp
  fake_frames.cpp
  fake_device.cpp
  fake_media.cpp
  fake_sysfs.cpp
  user_copy.cpp
)
target_link_libraries(fakev4l2 PRIVATE ${OpenCV_LIBS} ${CMAKE_DL_LIBS} Threads::Threads
  shadescan_warnings)
# Preloaded into tools such as v4l2-ctl and sh, which carry no sanitizer runtime: the fake is
# never instrumented, whatever SHADESCAN_SANITIZE says.
if(SHADESCAN_SANITIZE)
  target_compile_options(fakev4l2 PRIVATE -fno-sanitize=all)
  target_link_options(fakev4l2 PRIVATE -fno-sanitize=all)
endif()
# Preloaded into tools such as v4l2-ctl: export only the interposed C symbols.
# A fixed place, so tests configured before this folder can name it in LD_PRELOAD.
set_target_properties(fakev4l2 PROPERTIES CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/fakev4l2
  VISIBILITY_INLINES_HIDDEN ON)

# Tests: the real v4l2-ctl and cam against the fake, and the fake's own fault script.
file(GLOB fakev4l2_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${fakev4l2_tests})
  get_filename_component(name ${src} NAME_WE)
  # test_fake_device talks to the fake in-process: its main() preloads the fake.
  if(name STREQUAL "test_fake_device")
    add_executable(fakev4l2_${name} ${src} preload_main.cpp)
    target_link_libraries(fakev4l2_${name} PRIVATE GTest::gtest)
  else()
    add_executable(fakev4l2_${name} ${src})
    target_link_libraries(fakev4l2_${name} PRIVATE GTest::gtest_main)
  endif()
  target_link_libraries(fakev4l2_${name} PRIVATE Threads::Threads shadescan_warnings)
  target_include_directories(fakev4l2_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(fakev4l2_${name} PRIVATE
    FAKEV4L2_LIBRARY="$<TARGET_FILE:fakev4l2>" SHADESCAN_BUILD_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(fakev4l2_${name} fakev4l2)
  gtest_discover_tests(fakev4l2_${name} PROPERTIES ENVIRONMENT "${SHADESCAN_TEST_ENV}"
    DISCOVERY_TIMEOUT 60)
endforeach()
