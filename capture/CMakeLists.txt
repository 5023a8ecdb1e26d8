# capture: frame sources. Replay (the file-backed fake camera) and the watch folder here; live
# cameras in camera/ (shadescan_camera). Decodes through io's images, never links the pipeline.
shadescan_library(shadescan_capture
  HEADERS frame.hpp source.hpp latest_slot.hpp camera_options.hpp content_key.hpp
          attempt_log.hpp replay_source.hpp video_reader.hpp watch_source.hpp
  SOURCES source.cpp content_key.cpp attempt_log.cpp replay_source.cpp video_loader.cpp
          watch_source.cpp
  PUBLIC shadescan_base opencv_core
  PRIVATE shadescan_images ${CMAKE_DL_LIBS})
target_compile_definitions(shadescan_capture PRIVATE
  SHADESCAN_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SHADESCAN_MODULE_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# Video replay through OpenCV's videoio, loaded with dlopen only when a video is replayed
# (video_reader.hpp): no program links videoio, so none pays its 243 libraries at start.
add_library(shadescan_video MODULE video_module.cpp)
set_target_properties(shadescan_video PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
# Only video_reader.hpp of capture: the module links none of capture's code.
target_include_directories(shadescan_video PRIVATE ${PROJECT_BINARY_DIR}/include/shadescan_capture)
target_link_libraries(shadescan_video PRIVATE opencv_videoio opencv_core shadescan_warnings)
install(TARGETS shadescan_video LIBRARY DESTINATION lib/shadescan)  # base/module.hpp
# Whatever links capture may replay a video: the module is built with it.
add_dependencies(shadescan_capture shadescan_video)
add_subdirectory(camera)
