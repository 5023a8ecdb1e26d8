// The transfer a model reader child hands its parent: a round trip keeps the mesh, and every
// damage a child's mesh can carry (a face naming a missing vertex, a count that does not add up,
// bytes cut short) is refused before a vertex is built.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "io/model_transfer.hpp"
#include "support/error_kind.hpp"
#include "support/two_triangle_model.hpp"

namespace shadescan {
namespace {

using test::thrown_kind;

constexpr std::size_t header_bytes = 24;
constexpr HeldAttributes everything{true, true, true};

// The triangle indices are the transfer's last bytes.
void set_last_index(std::string& bytes, std::uint32_t value) {
  std::memcpy(bytes.data() + bytes.size() - sizeof value, &value, sizeof value);
}

TEST(ModelTransfer, RoundTripKeepsPointsAttributesAndFaces) {
  const Model in = test::two_triangles();
  const Model out = unflatten_model(flatten_model(in, everything));
  ASSERT_EQ(out.n_vertices(), 4u);
  ASSERT_EQ(out.n_faces(), 2u);
  ASSERT_TRUE(out.has_vertex_colors());
  ASSERT_TRUE(out.has_vertex_texcoords2D());
  for (const auto v : in.vertices()) {
    EXPECT_EQ(out.point(v), in.point(v));
    EXPECT_EQ(out.color(v), in.color(v));
    EXPECT_EQ(out.texcoord2D(v), in.texcoord2D(v));
    EXPECT_EQ(out.normal(v), in.normal(v));
  }
  // The second face is (0, 2, 3), counter-clockwise as it was.
  std::vector<int> face;
  for (const auto v : out.fv_range(out.face_handle(1))) face.push_back(v.idx());
  std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
  EXPECT_EQ(face, (std::vector<int>{0, 2, 3}));
}

TEST(ModelTransfer, OnlyTheAttributesTheFileHeldStay) {
  const Model out = unflatten_model(flatten_model(test::two_triangles(), {false, false, false}));
  EXPECT_FALSE(out.has_vertex_colors());
  EXPECT_FALSE(out.has_vertex_texcoords2D());
  EXPECT_EQ(out.n_faces(), 2u);
  // Normals are computed anew: the quad lies in a plane whose normal has a positive z.
  EXPECT_GT(out.normal(out.face_handle(0))[2], 0.0f);
}

// What fuzzing found (tests/fuzz/crashes/model_read/om-face-beyond-vertices): a mesh whose face
// names a vertex index past the last vertex crashed the renderer in the parent.
TEST(ModelTransfer, FaceBeyondTheVerticesIsRefused) {
  std::string bytes = flatten_model(test::two_triangles(), everything);
  set_last_index(bytes, 4);
  std::string msg;
  EXPECT_EQ(thrown_kind([&] { unflatten_model(bytes); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("beyond its vertices"), std::string::npos) << msg;
  set_last_index(bytes, 0xffffffffu);  // an invalid handle, -1
  EXPECT_EQ(thrown_kind([&] { unflatten_model(bytes); }), ErrorKind::bad_input);
}

TEST(ModelTransfer, EveryCutOrLengthenedTransferIsRefused) {
  const std::string bytes = flatten_model(test::two_triangles(), everything);
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_EQ(thrown_kind([&] { unflatten_model(bytes.substr(0, n)); }), ErrorKind::bad_input)
        << n << " of " << bytes.size() << " bytes";
  EXPECT_EQ(thrown_kind([&] { unflatten_model(bytes + '\0'); }), ErrorKind::bad_input);
}

TEST(ModelTransfer, CountsThatOverflowOrLieAreRefused) {
  std::string bytes = flatten_model(test::two_triangles(), everything);
  for (const std::uint64_t vertices :
       {std::uint64_t{5}, std::uint64_t{3}, ~std::uint64_t{0}, (~std::uint64_t{0}) / 35 + 1}) {
    std::string lie = bytes;
    std::memcpy(lie.data() + 8, &vertices, sizeof vertices);
    EXPECT_EQ(thrown_kind([&] { unflatten_model(lie); }), ErrorKind::bad_input) << vertices;
  }
  std::string bad_magic = bytes;
  bad_magic[0] = 'X';
  EXPECT_EQ(thrown_kind([&] { unflatten_model(bad_magic); }), ErrorKind::bad_input);
  std::string unknown_attribute = bytes;
  unknown_attribute[4] = 8;
  EXPECT_EQ(thrown_kind([&] { unflatten_model(unknown_attribute); }), ErrorKind::bad_input);
  ASSERT_EQ(bytes.size(), header_bytes + 4 * 35 + 2 * 12);  // the layout these cases assume
}

TEST(ModelTransfer, TriangleWithARepeatedVertexIsLeftOut) {
  std::string bytes = flatten_model(test::two_triangles(), everything);
  set_last_index(bytes, 0);  // (0, 2, 3) becomes (0, 2, 0)
  const Model out = unflatten_model(bytes);
  EXPECT_EQ(out.n_vertices(), 4u);
  EXPECT_EQ(out.n_faces(), 1u);
}

}  // namespace
}  // namespace shadescan
