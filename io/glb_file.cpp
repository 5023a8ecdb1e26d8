// The .glb writer: the model's arrays packed into one buffer, described by tinygltf's structs and
// serialised by tinygltf into memory (glb_file.hpp has the layout and the axes).
#define TINYGLTF_IMPLEMENTATION
#include "io/glb_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>  // tinygltf 2.7 uses std::ofstream even with TINYGLTF_NO_FS, without including it
#include <limits>
#include <sstream>
#include <vector>

#include "base/error.hpp"
#include "io/gltf.hpp"

namespace shadescan {
namespace {

// sRGB byte -> linear intensity (IEC 61966-2-1), as glTF's COLOR_0 wants it.
const std::array<float, 256>& srgb_to_linear() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[static_cast<std::size_t>(i)] =
          static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table;
}

// Appends the bytes of `values` to the buffer as one buffer view, and an accessor of `count`
// elements of `type` on it; returns the accessor's index.
template <typename T>
int add_array(tinygltf::Model& g, const std::vector<T>& values, std::size_t count, int type,
              int component_type, int target) {
  std::vector<unsigned char>& data = g.buffers[0].data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();  // every array is of 4-byte values: the views stay aligned
  view.byteLength = values.size() * sizeof(T);
  view.target = target;
  data.resize(data.size() + view.byteLength);
  std::memcpy(data.data() + view.byteOffset, values.data(), view.byteLength);
  g.bufferViews.push_back(std::move(view));

  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(g.bufferViews.size() - 1);
  accessor.byteOffset = 0;
  accessor.componentType = component_type;
  accessor.count = count;
  accessor.type = type;
  g.accessors.push_back(std::move(accessor));
  return static_cast<int>(g.accessors.size() - 1);
}

}  // namespace

std::string glb_bytes(const Model& model, const std::string& name) {
  const std::size_t n = model.n_vertices();
  if (n == 0 || model.n_faces() == 0)
    throw Error(ErrorKind::bad_input, "the model has no face to write as .glb");

  float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  float hi[2] = {-lo[0], -lo[1]};
  for (const auto v : model.vertices()) {
    const auto& p = model.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(ErrorKind::bad_input, "the model has a vertex that is not a finite point");
    for (int i = 0; i < 2; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  const float cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
  constexpr float s = glb_metres_per_unit;

  std::vector<float> positions;
  positions.reserve(3 * n);
  std::vector<double> min(3, std::numeric_limits<double>::max());
  std::vector<double> max(3, -std::numeric_limits<double>::max());
  for (const auto v : model.vertices()) {
    const auto& p = model.point(v);
    const float q[3] = {(p[0] - cx) * s, (p[1] - cy) * s, p[2] * s};
    for (int i = 0; i < 3; ++i) {
      positions.push_back(q[i]);
      // The accessor's bounds are those of the floats stored, as the specification requires.
      min[static_cast<std::size_t>(i)] = std::min(min[static_cast<std::size_t>(i)], double{q[i]});
      max[static_cast<std::size_t>(i)] = std::max(max[static_cast<std::size_t>(i)], double{q[i]});
    }
  }

  // Normals: the model's when it has them (build_model's do), else from its faces.
  Model with_normals;
  const Model* m = &model;
  if (!model.has_vertex_normals()) {
    with_normals = model;
    with_normals.request_face_normals();
    with_normals.request_vertex_normals();
    with_normals.update_normals();
    m = &with_normals;
  }
  std::vector<float> normals;
  normals.reserve(3 * n);
  for (const auto v : m->vertices()) {
    const auto& d = m->normal(v);
    const double len = std::sqrt(double{d[0]} * d[0] + double{d[1]} * d[1] + double{d[2]} * d[2]);
    if (std::isfinite(len) && len > 1e-12) {
      for (int i = 0; i < 3; ++i) normals.push_back(static_cast<float>(d[i] / len));
    } else {
      normals.insert(normals.end(), {0.0f, 0.0f, 1.0f});
    }
  }

  std::vector<std::uint32_t> indices;
  indices.reserve(3 * model.n_faces());
  for (const auto f : model.faces()) {
    for (const auto v : model.fv_range(f)) indices.push_back(static_cast<std::uint32_t>(v.idx()));
  }

  tinygltf::Model g;
  g.asset.version = "2.0";
  g.asset.generator = "shadescan " SHADESCAN_VERSION;
  g.buffers.emplace_back();
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  const int position = add_array(g, positions, n, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TARGET_ARRAY_BUFFER);
  g.accessors[static_cast<std::size_t>(position)].minValues = min;
  g.accessors[static_cast<std::size_t>(position)].maxValues = max;
  primitive.attributes["POSITION"] = position;
  primitive.attributes["NORMAL"] =
      add_array(g, normals, n, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                TINYGLTF_TARGET_ARRAY_BUFFER);
  if (model.has_vertex_colors()) {
    const auto& linear = srgb_to_linear();
    std::vector<float> colours;
    colours.reserve(3 * n);
    for (const auto v : model.vertices()) {
      const auto& c = model.color(v);  // RGB bytes
      for (int i = 0; i < 3; ++i) colours.push_back(linear[c[i]]);
    }
    primitive.attributes["COLOR_0"] =
        add_array(g, colours, n, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                  TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (model.has_vertex_texcoords2D()) {
    std::vector<float> uv;
    uv.reserve(2 * n);
    for (const auto v : model.vertices()) {
      const auto& t = model.texcoord2D(v);
      uv.push_back(t[0]);
      uv.push_back(1.0f - t[1]);  // glTF's v runs down the image
    }
    primitive.attributes["TEXCOORD_0"] = add_array(
        g, uv, n, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  primitive.indices =
      add_array(g, indices, indices.size(), TINYGLTF_TYPE_SCALAR,
                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  // The .glb container counts its length in 32 bits.
  if (g.buffers[0].data.size() > (std::size_t{1} << 31))
    throw Error(ErrorKind::bad_input, "the model is too large for a .glb (over 2 GiB)");

  tinygltf::Material material;
  material.name = name;
  material.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 1.0;
  material.doubleSided = true;
  g.materials.push_back(std::move(material));
  primitive.material = 0;

  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(primitive));
  g.meshes.push_back(std::move(mesh));
  tinygltf::Node node;
  node.name = name;
  node.mesh = 0;
  g.nodes.push_back(std::move(node));
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  g.scenes.push_back(std::move(scene));
  g.defaultScene = 0;

  std::ostringstream out(std::ios::out | std::ios::binary);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&g, out, /*prettyPrint=*/false, /*writeBinary=*/true) || !out)
    throw Error(ErrorKind::io, "tinygltf could not serialise the model as .glb");
  return std::move(out).str();
}

}  // namespace shadescan
