#pragma once
// The benchmark's scanned shapes: meshes of Debian's libcgal-demo data (animals, a dragon, a
// man), each painted and pictured in several poses (synth/mesh_scene.hpp). The meshes are read
// from the installed package, never copied into this tree.
//
// Half of them are the tuning set, half are held out: a change to a mode may be tuned on the
// first and must then be reported on the second as well (the report gives both means).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "synth/mesh_scene.hpp"

namespace shadescan::eval {

struct ScannedScene {
  std::string name;  // "<mesh>-<pose>", e.g. "armadillo-1"
  std::string mesh;  // the .off file's stem in libcgal-demo's data/meshes/
  synth::MeshPose pose;
  int paints = 2;
  bool held_out = false;
};

const std::vector<ScannedScene>& scanned_scenes();
const ScannedScene* find_scanned(const std::string& name);

// Debian's libcgal-demo ships its data as this tarball.
inline constexpr const char* cgal_data_tarball = "/usr/share/doc/libcgal-demo/data.tar.gz";

// The directory the meshes are read from: $SHADESCAN_MESHES when set (a directory holding the
// .off files), else the meshes of cgal_data_tarball, extracted once per process into a temporary
// directory (removed at exit). nullopt when neither is there. Throws Error(usage) when
// $SHADESCAN_MESHES is not a directory, Error(io) when the tarball cannot be extracted.
std::optional<std::filesystem::path> mesh_directory();

// An .off mesh, read by OpenMesh; polygons are split into fans. Throws Error(bad_input).
synth::TriangleMesh load_off(const std::filesystem::path& path);

// The scene's picture and truth. Throws Error(usage) when the meshes are not installed.
synth::Scene make_scanned_scene(const ScannedScene& scene, const synth::SceneOptions& options);

}  // namespace shadescan::eval
