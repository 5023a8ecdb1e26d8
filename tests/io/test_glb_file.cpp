// The .glb writer on the hand-made two-triangle model, read back with tinygltf's own loader: the
// container, the counts, every attribute's values (positions by the documented mapping, unit
// normals, linear colours, flipped texcoords), POSITION's min and max, and the winding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "io/glb_file.hpp"
#include "io/gltf.hpp"
#include "io/model_files.hpp"
#include "support/error_kind.hpp"
#include "support/temp_dir.hpp"
#include "support/two_triangle_model.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// sRGB byte -> linear, written out here from IEC 61966-2-1, not taken from the writer.
double linear(int byte) {
  const double c = byte / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// The float elements of an accessor, tightly packed or strided.
std::vector<float> floats(const tinygltf::Model& g, int index, int components) {
  const tinygltf::Accessor& a = g.accessors.at(static_cast<std::size_t>(index));
  EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_FALSE(a.normalized);
  const tinygltf::BufferView& v = g.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const std::vector<unsigned char>& data = g.buffers.at(static_cast<std::size_t>(v.buffer)).data;
  const std::size_t stride = v.byteStride ? v.byteStride : sizeof(float) * components;
  std::vector<float> out;
  for (std::size_t i = 0; i < a.count; ++i) {
    const std::size_t at = v.byteOffset + a.byteOffset + i * stride;
    EXPECT_LE(at + sizeof(float) * components, v.byteOffset + v.byteLength);
    EXPECT_EQ(at % 4, 0u) << "glTF aligns vertex attributes to 4 bytes";
    for (int c = 0; c < components; ++c) {
      float f = 0;
      std::memcpy(&f, data.data() + at + sizeof(float) * c, sizeof f);
      out.push_back(f);
    }
  }
  return out;
}

class Glb : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto files = write_model(model_, dir_.path(), "m", "glb", {});
    ASSERT_EQ(files, std::vector<fs::path>{dir_ / "m.glb"});
    bytes_ = slurp(dir_ / "m.glb");
    std::string err, warn;
    tinygltf::TinyGLTF loader;
    ASSERT_TRUE(loader.LoadBinaryFromMemory(&g_, &err, &warn,
                                            reinterpret_cast<const unsigned char*>(bytes_.data()),
                                            static_cast<unsigned int>(bytes_.size())))
        << err;
    EXPECT_EQ(warn, "");
    ASSERT_EQ(g_.meshes.size(), 1u);
    ASSERT_EQ(g_.meshes[0].primitives.size(), 1u);
  }
  const tinygltf::Primitive& primitive() const { return g_.meshes[0].primitives[0]; }
  int attribute(const std::string& name) const {
    const auto at = primitive().attributes.find(name);
    EXPECT_NE(at, primitive().attributes.end()) << name;
    return at == primitive().attributes.end() ? -1 : at->second;
  }

  test::TempDir dir_;
  Model model_ = test::two_triangles();
  std::string bytes_;
  tinygltf::Model g_;
};

TEST_F(Glb, IsABinaryGltf2ContainerOfTheFilesLength) {
  ASSERT_GE(bytes_.size(), 20u);
  EXPECT_EQ(bytes_.substr(0, 4), "glTF");
  std::uint32_t version = 0, length = 0;
  std::memcpy(&version, bytes_.data() + 4, 4);
  std::memcpy(&length, bytes_.data() + 8, 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(length, bytes_.size());
  EXPECT_EQ(bytes_.substr(16, 4), "JSON");
  EXPECT_EQ(g_.asset.version, "2.0");
  EXPECT_EQ(g_.asset.generator.rfind("shadescan ", 0), 0u) << g_.asset.generator;
  ASSERT_EQ(g_.scenes.size(), 1u);
  EXPECT_EQ(g_.defaultScene, 0);
  ASSERT_EQ(g_.scenes[0].nodes, std::vector<int>{0});
  ASSERT_EQ(g_.nodes.size(), 1u);
  EXPECT_EQ(g_.nodes[0].mesh, 0);
  // No transform on the node: the positions are already in glTF's axes and metres.
  EXPECT_TRUE(g_.nodes[0].matrix.empty());
  EXPECT_TRUE(g_.nodes[0].translation.empty());
  EXPECT_TRUE(g_.nodes[0].scale.empty());
  EXPECT_EQ(g_.buffers.size(), 1u);
  EXPECT_TRUE(g_.buffers[0].uri.empty()) << "the buffer is the .glb's BIN chunk";
}

TEST_F(Glb, TrianglesWithCountsOfTheModel) {
  const tinygltf::Primitive& p = primitive();
  EXPECT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
  for (const char* name : {"POSITION", "NORMAL", "COLOR_0", "TEXCOORD_0"})
    EXPECT_EQ(g_.accessors.at(static_cast<std::size_t>(attribute(name))).count, model_.n_vertices())
        << name;
  const tinygltf::Accessor& idx = g_.accessors.at(static_cast<std::size_t>(p.indices));
  EXPECT_EQ(idx.type, TINYGLTF_TYPE_SCALAR);
  ASSERT_EQ(idx.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  ASSERT_EQ(idx.count, 3 * model_.n_faces());
  const tinygltf::BufferView& v = g_.bufferViews.at(static_cast<std::size_t>(idx.bufferView));
  EXPECT_EQ(v.target, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  std::vector<std::uint32_t> indices(idx.count);
  std::memcpy(indices.data(), g_.buffers[0].data.data() + v.byteOffset + idx.byteOffset,
              indices.size() * 4);
  // The faces of two_triangles(), corner for corner.
  EXPECT_EQ(indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST_F(Glb, PositionsFollowTheDocumentedMappingWithTheirMinAndMax) {
  const tinygltf::Accessor& a = g_.accessors.at(static_cast<std::size_t>(attribute("POSITION")));
  EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC3);
  const std::vector<float> p = floats(g_, attribute("POSITION"), 3);
  ASSERT_EQ(p.size(), 12u);
  // two_triangles spans x 0..4, y 0..2: the middle (2, 1) goes to the origin, millimetres to
  // metres, depth kept from 0.
  const double expected[4][3] = {{-0.002, -0.001, 0.001},
                                 {0.002, -0.001, 0.002},
                                 {0.002, 0.001, 0.003},
                                 {-0.002, 0.001, 0.004}};
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p[static_cast<std::size_t>(3 * i + c)], expected[i][c], 1e-9) << i << "," << c;
  }
  ASSERT_EQ(a.minValues.size(), 3u);
  ASSERT_EQ(a.maxValues.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    float lo = p[static_cast<std::size_t>(c)], hi = lo;
    for (int i = 1; i < 4; ++i) {
      lo = std::min(lo, p[static_cast<std::size_t>(3 * i + c)]);
      hi = std::max(hi, p[static_cast<std::size_t>(3 * i + c)]);
    }
    // Exactly the stored floats' bounds, as the specification requires.
    EXPECT_EQ(a.minValues[static_cast<std::size_t>(c)], double{lo}) << c;
    EXPECT_EQ(a.maxValues[static_cast<std::size_t>(c)], double{hi}) << c;
  }
  EXPECT_NEAR(a.minValues[2], 0.001, 1e-9);
  EXPECT_NEAR(a.maxValues[2], 0.004, 1e-9);
}

// glTF's front faces are counter-clockwise: each triangle, taken in index order, faces +Z (the
// viewer of a glTF asset), as the model's faces face its camera.
TEST_F(Glb, FacesWindCounterClockwiseTowardsPlusZ) {
  const std::vector<float> p = floats(g_, attribute("POSITION"), 3);
  const unsigned faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    const auto at = [&](unsigned v, int c) { return double{p[3 * v + static_cast<unsigned>(c)]}; };
    const double ux = at(f[1], 0) - at(f[0], 0), uy = at(f[1], 1) - at(f[0], 1);
    const double vx = at(f[2], 0) - at(f[0], 0), vy = at(f[2], 1) - at(f[0], 1);
    EXPECT_GT(ux * vy - uy * vx, 0);
  }
}

TEST_F(Glb, NormalsAreTheModelsOfUnitLength) {
  const std::vector<float> n = floats(g_, attribute("NORMAL"), 3);
  ASSERT_EQ(n.size(), 12u);
  int i = 0;
  for (const auto v : model_.vertices()) {
    const auto& m = model_.normal(v);
    const double len = std::hypot(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
    EXPECT_NEAR(len, 1.0, 1e-6) << i;
    const double m_len = std::hypot(m[0], m[1], m[2]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[3 * i + c], m[c] / m_len, 1e-6) << i << "," << c;
    // The quad rises towards +y and +x but faces the camera.
    EXPECT_GT(n[3 * i + 2], 0.5) << i;
    ++i;
  }
}

TEST_F(Glb, ColoursAreThePixelsDecodedFromSrgb) {
  const tinygltf::Accessor& a = g_.accessors.at(static_cast<std::size_t>(attribute("COLOR_0")));
  EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC3);
  const std::vector<float> c = floats(g_, attribute("COLOR_0"), 3);
  const int rgb[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(c[static_cast<std::size_t>(3 * i + k)], linear(rgb[i][k]), 1e-6) << i;
  }
  // Worked out by hand: 10/255 is below the sRGB knee (linear part), 30/255 above.
  EXPECT_NEAR(c[9], 10 / 255.0 / 12.92, 1e-7);
  EXPECT_NEAR(c[11], 0.012983, 1e-6);
}

TEST_F(Glb, TexcoordsAreTheModelsWithVFromTheTop) {
  const std::vector<float> t = floats(g_, attribute("TEXCOORD_0"), 2);
  const float model_uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(t[static_cast<std::size_t>(2 * i)], model_uv[i][0]) << i;
    EXPECT_FLOAT_EQ(t[static_cast<std::size_t>(2 * i + 1)], 1 - model_uv[i][1]) << i;
  }
}

TEST_F(Glb, MaterialShowsTheVertexColoursFromBothSides) {
  ASSERT_EQ(g_.materials.size(), 1u);
  EXPECT_EQ(primitive().material, 0);
  const tinygltf::Material& m = g_.materials[0];
  EXPECT_EQ(m.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{1, 1, 1, 1}));
  EXPECT_EQ(m.pbrMetallicRoughness.metallicFactor, 0.0);
  EXPECT_TRUE(m.doubleSided);
  EXPECT_EQ(m.pbrMetallicRoughness.baseColorTexture.index, -1);
}

TEST(GlbWrite, ModelWithoutFacesOrWithANonFinitePointIsRefusedAndNothingIsWritten) {
  test::TempDir dir;
  Model empty;
  EXPECT_EQ(test::thrown_kind([&] { write_model(empty, dir.path(), "m", "glb", {}); }),
            ErrorKind::bad_input);
  Model bad = test::two_triangles();
  bad.set_point(bad.vertex_handle(2), Model::Point(1, std::nanf(""), 0));
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { write_model(bad, dir.path(), "m", "glb", {}); }, &msg),
            ErrorKind::bad_input);
  EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(GlbWrite, ModelWithoutNormalsGetsThemFromItsFaces) {
  Model m = test::two_triangles();
  m.release_vertex_normals();
  ASSERT_FALSE(m.has_vertex_normals());
  const std::string bytes = glb_bytes(m, "m");
  tinygltf::Model g;
  std::string err, warn;
  tinygltf::TinyGLTF loader;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&g, &err, &warn,
                                          reinterpret_cast<const unsigned char*>(bytes.data()),
                                          static_cast<unsigned int>(bytes.size())))
      << err;
  const std::vector<float> n = floats(g, g.meshes[0].primitives[0].attributes.at("NORMAL"), 3);
  ASSERT_EQ(n.size(), 12u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::hypot(n[3 * i], n[3 * i + 1], n[3 * i + 2]), 1.0, 1e-6) << i;
    EXPECT_GT(n[3 * i + 2], 0.5) << i;
  }
}

// A .glb is written for viewers: reading one back is refused with a clear reason, not handed to
// OpenMesh, which cannot read it.
TEST(GlbRead, IsRefusedNamingTheFile) {
  test::TempDir dir;
  write_model(test::two_triangles(), dir.path(), "m", "glb", {});
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { read_model(dir / "m.glb"); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find((dir / "m.glb").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find(".om"), std::string::npos) << msg;
}

}  // namespace
}  // namespace shadescan
