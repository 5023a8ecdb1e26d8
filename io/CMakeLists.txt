# io: two libraries, so that the frame sources can decode images without linking the algorithms.
#   shadescan_images  image decoding (bounded, complete files only) and PNG writing
#   shadescan_models  the OpenMesh model built from a reconstruction, and the model files
#                     (.glb through tinygltf, compiled here: io/gltf.hpp says how)
#   The codecs are the libraries themselves (libjpeg-turbo, libpng, libwebp), never OpenCV's
#   imgcodecs, which pulls in 139 shared libraries (GDAL, GDCM, ...) at every program start.
shadescan_library(shadescan_images
  HEADERS image_decode.hpp jpeg_decode.hpp png_decode.hpp webp_decode.hpp png_file.hpp
  SOURCES image_decode.cpp jpeg_decode.cpp png_decode.cpp webp_decode.cpp png_file.cpp
  PUBLIC shadescan_base opencv_core
  PRIVATE PkgConfig::TURBOJPEG PkgConfig::PNG PkgConfig::WEBP opencv_imgproc)

shadescan_library(shadescan_models
  HEADERS model.hpp model_faces.hpp model_files.hpp model_transfer.hpp ply_header.hpp glb_file.hpp gltf.hpp
  SOURCES model.cpp model_faces.cpp model_files.cpp model_transfer.cpp ply_header.cpp glb_file.cpp
  PUBLIC shadescan_pipeline shadescan_base OpenMeshCore
  PRIVATE shadescan_images nlohmann_json::nlohmann_json)
# tinygltf's header, as a system header (its code is not warning-clean under -Wpedantic).
target_include_directories(shadescan_models SYSTEM PUBLIC ${TINYGLTF_INCLUDE_DIR})
# OpenMesh's headers are not warning-clean under -Wpedantic: include them as system headers.
get_target_property(_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
if(_om_inc)
  target_include_directories(shadescan_models SYSTEM PUBLIC ${_om_inc})
  if(TARGET shadescan_models_headers)
    target_include_directories(shadescan_models_headers SYSTEM PRIVATE ${_om_inc})
  endif()
endif()
