cmake_minimum_required(VERSION 3.25)
project(shadescan VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# One version for every program's --version.
add_compile_definitions(SHADESCAN_VERSION="${PROJECT_VERSION}")

option(SHADESCAN_WERROR "treat compiler warnings in shadescan's own code as errors" ON)
# A comma-separated list for -fsanitize= (e.g. address,undefined), applied to every target.
set(SHADESCAN_SANITIZE "" CACHE STRING "sanitizers for -fsanitize=, e.g. address,undefined")
option(SHADESCAN_HEADER_CHECK "compile every library header on its own against what its target links" ON)

# Warnings for our own code only: every target below adds this interface library.
add_library(shadescan_warnings INTERFACE)
target_compile_options(shadescan_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SHADESCAN_WERROR}>:-Werror>
  # GCC 12 reports maybe-uninitialized inside std::construct_at for OpenMesh's property vectors at
  # -O2, in system headers, on code that is correct: a known false positive of that compiler.
  # Likewise -Wrestrict inside std::string's inlined memcpy (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>)
if(SHADESCAN_SANITIZE)
  add_compile_options(-fsanitize=${SHADESCAN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SHADESCAN_SANITIZE})
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
# CGAL's package ships a FindOpenMesh.cmake that cannot find Debian's OpenMesh: use the config.
find_package(OpenMesh CONFIG REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
# tinygltf (libtinygltf-dev): its header only, compiled into shadescan_models (io/gltf.hpp).
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng16)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)

# Third-party headers are system headers, so their warnings never fail our build.
foreach(dep_dirs OpenCV_INCLUDE_DIRS)
  include_directories(SYSTEM ${${dep_dirs}})
endforeach()

# The layering (README.md, "Architecture"): a library's headers are reachable as
# "<folder>/<file>.hpp" only from targets that link it. No target exports the source root; each
# library gets an include tree of its own in the build directory holding links to its headers,
# and exports that. With SHADESCAN_HEADER_CHECK each header is also compiled alone against what
# its target links, so a header that reaches into a library its target does not link fails the
# build even when no source of the target includes it.
#   shadescan_library(NAME HEADERS h... SOURCES s... [PUBLIC libs...] [PRIVATE libs...])
function(shadescan_library name)
  cmake_parse_arguments(ARG "" "" "HEADERS;SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/include/${name})
  file(REMOVE_RECURSE ${root})
  set(checks "")
  foreach(header ${ARG_HEADERS})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${header})
    get_filename_component(dir ${root}/${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${header} ${root}/${rel} SYMBOLIC)
    set(check ${PROJECT_BINARY_DIR}/header_check/${rel}.cpp)
    file(CONFIGURE OUTPUT ${check} CONTENT "#include \"${rel}\"\n")
    list(APPEND checks ${check})
  endforeach()
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${root})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} shadescan_warnings)
  if(SHADESCAN_HEADER_CHECK AND checks)
    add_library(${name}_headers OBJECT ${checks})
    target_link_libraries(${name}_headers PRIVATE ${name} ${ARG_PRIVATE} shadescan_warnings)
  endif()
endfunction()

enable_testing()
# OFF builds only what is installed (the Debian package's build with DEB_BUILD_OPTIONS=nocheck):
# no tests/, no bench/, and neither GoogleTest nor Google Benchmark is needed.
# Not BUILD_TESTING: CGAL's package configuration (found above) declares that one, OFF.
option(SHADESCAN_BUILD_TESTS "build the tests (tests/) and the benchmark (bench/)" ON)

# Each folder owns its CMakeLists.txt, in the order of the layers; man/ (the manual pages) before
# tests/, which checks them.
foreach(dir base pipeline io capture config daemon synth eval render cli man)
  add_subdirectory(${dir})
endforeach()
if(SHADESCAN_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
# libFuzzer targets (tests/fuzz, scripts/fuzz): clang only, with -DSHADESCAN_SANITIZE.
option(SHADESCAN_FUZZ "build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(SHADESCAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
