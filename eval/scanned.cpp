#include "eval/scanned.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/hash.hpp"
#include "base/text.hpp"

extern char** environ;

namespace shadescan::eval {
namespace {

namespace fs = std::filesystem;

std::vector<ScannedScene> make_list() {
  // Three poses each: as the mesh lies, turned a third of the way round and tipped towards the
  // camera, turned the other way and tipped away.
  const synth::MeshPose poses[] = {{0, 0}, {120, 25}, {-100, -20}};
  struct Entry {
    const char* mesh;
    int paints;
    bool held_out;
  };
  const Entry meshes[] = {
      {"armadillo", 3, false}, {"bull", 2, false},
      {"camel", 2, false},     {"cow", 4, false},
      {"bear", 3, true},       {"elephant", 2, true},
      {"elk", 3, true},        {"ChineseDragon-10kv", 4, true},
  };
  std::vector<ScannedScene> out;
  for (const Entry& m : meshes) {
    for (int i = 0; i < 3; ++i) {
      ScannedScene s;
      s.name = std::string(m.mesh) + "-" + std::to_string(i);
      s.mesh = m.mesh;
      s.pose = poses[i];
      s.paints = m.paints;
      s.held_out = m.held_out;
      out.push_back(std::move(s));
    }
  }
  return out;
}

// Runs tar to extract the meshes; tar, not a library of our own, reads Debian's tarball.
void extract(const fs::path& tarball, const fs::path& dir) {
  std::vector<std::string> args{"tar", "-xzf",       tarball.string(),
                                "-C",  dir.string(), "--strip-components=2"};
  std::map<std::string, bool> seen;
  for (const auto& s : scanned_scenes()) {
    if (!seen[s.mesh]) args.push_back("data/meshes/" + s.mesh + ".off");
    seen[s.mesh] = true;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "tar", nullptr, nullptr, argv.data(), environ);
  if (rc != 0) throw Error(ErrorKind::io, "cannot run tar: " + errno_text(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error(ErrorKind::io, "tar could not extract the meshes of " + tarball.string());
}

}  // namespace

const std::vector<ScannedScene>& scanned_scenes() {
  static const std::vector<ScannedScene> list = make_list();
  return list;
}

const ScannedScene* find_scanned(const std::string& name) {
  for (const auto& s : scanned_scenes())
    if (s.name == name) return &s;
  return nullptr;
}

std::optional<fs::path> mesh_directory() {
  if (const char* dir = std::getenv("SHADESCAN_MESHES"); dir && *dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw Error(ErrorKind::usage, std::string("SHADESCAN_MESHES=") + dir + " is not a directory");
    return fs::path(dir);
  }
  static std::mutex lock;
  static std::unique_ptr<TempDirectory> extracted;
  const std::scoped_lock guard(lock);
  if (extracted) return extracted->path();
  std::error_code ec;
  if (!fs::is_regular_file(cgal_data_tarball, ec)) return std::nullopt;
  auto dir = std::make_unique<TempDirectory>(fs::temp_directory_path());
  extract(cgal_data_tarball, dir->path());
  extracted = std::move(dir);
  return extracted->path();
}

synth::TriangleMesh load_off(const fs::path& path) {
  OpenMesh::PolyMesh_ArrayKernelT<> mesh;
  if (!OpenMesh::IO::read_mesh(mesh, path.string()))
    throw Error(ErrorKind::bad_input, "cannot read the mesh " + path.string());
  synth::TriangleMesh out;
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(ErrorKind::bad_input, "the mesh " + path.string() + " has a point not finite");
    out.points.emplace_back(p[0], p[1], p[2]);
  }
  for (const auto f : mesh.faces()) {
    std::vector<int> ring;
    for (const auto v : mesh.fv_range(f)) ring.push_back(v.idx());
    for (std::size_t i = 2; i < ring.size(); ++i)
      out.faces.push_back({ring[0], ring[i - 1], ring[i]});
  }
  if (out.faces.empty())
    throw Error(ErrorKind::bad_input, "the mesh " + path.string() + " has no face");
  return out;
}

synth::Scene make_scanned_scene(const ScannedScene& scene, const synth::SceneOptions& options) {
  const auto dir = mesh_directory();
  if (!dir)
    throw Error(ErrorKind::usage, "scene " + scene.name +
                                      " needs the scanned meshes: install "
                                      "libcgal-demo (apt-get install libcgal-demo) or set "
                                      "SHADESCAN_MESHES to a directory of .off files");
  // One mesh serves its three poses: read once per process.
  static std::mutex lock;
  static std::map<std::string, synth::TriangleMesh> cache;
  const synth::TriangleMesh* mesh = nullptr;
  {
    const std::scoped_lock guard(lock);
    auto it = cache.find(scene.mesh);
    if (it == cache.end())
      it = cache.emplace(scene.mesh, load_off(*dir / (scene.mesh + ".off"))).first;
    mesh = &it->second;
  }
  Fnv1a h;
  h.add(scene.name);
  return synth::mesh_scene(scene.name, *mesh, scene.pose, scene.paints, h.value(), options);
}

}  // namespace shadescan::eval
