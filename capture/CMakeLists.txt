# Frame sources: replay (the file-backed fake camera) and the watch folder. Live cameras live in
# camera/ (target shadescan_camera), built when that folder has its CMakeLists.txt.
add_library(shadescan_capture
  source.cpp
  owned_fd.cpp
  content_key.cpp
  directories.cpp
  replay_source.cpp
  watch_source.cpp
)
target_include_directories(shadescan_capture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadescan_capture
  PUBLIC shadescan_pipeline ${OpenCV_LIBS}
  PRIVATE shadescan_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/camera/CMakeLists.txt)
  add_subdirectory(camera)
endif()
