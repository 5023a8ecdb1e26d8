#pragma once
// tinygltf (Debian's libtinygltf-dev) as shadescan compiles it: every file that uses tinygltf
// includes it through here, so that all agree on its configuration, and io/glb_file.cpp alone
// compiles its implementation (TINYGLTF_IMPLEMENTATION).
//
// Debian also ships it as a shared library (libtinygltf.so, linking libstb.so). shadescan only
// serialises its own meshes to memory, so it compiles the header without what it never uses:
// no image decoding or encoding (stb_image: an attack surface and two more shared objects for
// every `reconstruct` to load) and no file access (bytes are written by base/files.hpp, the one
// atomic write). Its JSON is nlohmann-json, already a dependency.

#ifndef TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE
#endif
#ifndef TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#endif
#ifndef TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#endif
#ifndef TINYGLTF_NO_FS
#define TINYGLTF_NO_FS
#endif

#include <tiny_gltf.h>
