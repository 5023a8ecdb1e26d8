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

# Warnings are errors for our own code only: every target below adds this interface library.
add_library(shadescan_warnings INTERFACE)
target_compile_options(shadescan_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  # GCC 12 reports maybe-uninitialized inside std::construct_at for OpenMesh's property vectors at
  # -O2, in system headers, on code that is correct: a known false positive of that compiler.
  # Likewise -Wrestrict inside std::string's inlined memcpy (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
# CGAL's package ships a FindOpenMesh.cmake that cannot find Debian's OpenMesh: use the config.
find_package(OpenMesh CONFIG REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)

# Third-party headers are system headers, so their warnings never fail our build.
foreach(dep_dirs OpenCV_INCLUDE_DIRS)
  include_directories(SYSTEM ${${dep_dirs}})
endforeach()

enable_testing()

# Each folder owns its CMakeLists.txt; a folder that is not there yet is simply skipped.
foreach(dir pipeline synth capture config daemon eval render cli tests bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
