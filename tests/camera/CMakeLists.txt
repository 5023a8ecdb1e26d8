# Tests of the live camera sources. The V4L2, daemon and libcamera session tests run with
# libfakev4l2.so preloaded (their main() re-executes them with LD_PRELOAD, see
# tests/fakev4l2/preload_main.cpp), so the real open/ioctl/mmap/poll code path, or libcamera's,
# runs against the fake device.
file(GLOB camera_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${camera_tests})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "v4l2|libcamera_session|daemon_libcamera")
    add_executable(camera_${name} ${src} ${PROJECT_SOURCE_DIR}/tests/fakev4l2/preload_main.cpp)
    target_link_libraries(camera_${name} PRIVATE GTest::gtest)
    target_compile_definitions(camera_${name} PRIVATE
      FAKEV4L2_LIBRARY="${PROJECT_BINARY_DIR}/tests/fakev4l2/libfakev4l2.so"
      SHADESCAN_BUILD_DIR="${PROJECT_BINARY_DIR}")
    add_dependencies(camera_${name} fakev4l2)
  else()
    add_executable(camera_${name} ${src})
    target_link_libraries(camera_${name} PRIVATE GTest::gtest_main)
  endif()
  # The tests encode their frames with OpenCV; the project itself decodes with the codec libraries.
  target_link_libraries(camera_${name} PRIVATE shadescan_camera opencv_imgcodecs shadescan_warnings)
  target_include_directories(camera_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(name STREQUAL "test_libcamera_session")
    target_link_libraries(camera_${name} PRIVATE PkgConfig::LIBCAMERA)  # drives a session itself
  endif()
  if(name MATCHES "test_daemon_")
    target_link_libraries(camera_${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  gtest_discover_tests(camera_${name} PROPERTIES ENVIRONMENT "${SHADESCAN_TEST_ENV}"
    DISCOVERY_TIMEOUT 60)
endforeach()
# The daemon and CLI tests run shadescand and shadescan: build them first when they exist.
foreach(daemon_test camera_test_daemon_v4l2 camera_test_daemon_libcamera)
  if(TARGET shadescand AND TARGET ${daemon_test})
    add_dependencies(${daemon_test} shadescand)
  endif()
endforeach()
if(TARGET shadescan AND TARGET camera_test_devices_v4l2)
  add_dependencies(camera_test_devices_v4l2 shadescan)
endif()
if(TARGET shadescan AND TARGET camera_test_grab_v4l2)
  add_dependencies(camera_test_grab_v4l2 shadescan)
endif()
