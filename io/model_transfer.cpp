#include "io/model_transfer.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#include "base/error.hpp"

namespace shadescan {
namespace {

// Host byte order on both ends: the two processes are the same program on the same machine.
constexpr char magic[4] = {'S', 'S', 'M', '1'};
constexpr std::uint32_t bit_colors = 1, bit_texcoords = 2, bit_normals = 4;

struct Header {
  char magic[4];
  std::uint32_t held;
  std::uint64_t vertices;
  std::uint64_t triangles;
};

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// Reads fixed-size values off the front of the transfer; running out is a damaged transfer.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : rest_(bytes) {}
  template <class T>
  T take() {
    T value;
    if (rest_.size() < sizeof value) throw Error(ErrorKind::bad_input, "model transfer cut short");
    std::memcpy(&value, rest_.data(), sizeof value);
    rest_.remove_prefix(sizeof value);
    return value;
  }
  std::size_t left() const { return rest_.size(); }

 private:
  std::string_view rest_;
};

}  // namespace

std::string flatten_model(const Model& model, HeldAttributes held) {
  const std::size_t nv = model.n_vertices();
  std::vector<std::uint32_t> triangles;
  triangles.reserve(model.n_faces() * 3);
  for (const auto f : model.faces()) {
    // Indices go as they are, even those naming no vertex: the parent refuses such a mesh.
    std::uint32_t idx[3];
    int n = 0;
    for (const auto v : model.fv_range(f)) {
      if (n == 3) {
        n = 4;
        break;
      }
      idx[n++] = static_cast<std::uint32_t>(v.idx());
    }
    if (n == 3) triangles.insert(triangles.end(), idx, idx + 3);
  }
  held.colors = held.colors && model.has_vertex_colors();
  held.texcoords = held.texcoords && model.has_vertex_texcoords2D();
  held.normals = held.normals && model.has_vertex_normals();

  Header h{};
  std::memcpy(h.magic, magic, sizeof magic);
  h.held = (held.colors ? bit_colors : 0) | (held.texcoords ? bit_texcoords : 0) |
           (held.normals ? bit_normals : 0);
  h.vertices = nv;
  h.triangles = triangles.size() / 3;
  std::string out;
  put(out, h);
  for (const auto v : model.vertices()) {
    put(out, model.point(v));
    if (held.colors) put(out, model.color(v));
    if (held.texcoords) put(out, model.texcoord2D(v));
    if (held.normals) put(out, model.normal(v));
  }
  out.append(reinterpret_cast<const char*>(triangles.data()),
             triangles.size() * sizeof(std::uint32_t));
  return out;
}

Model unflatten_model(std::string_view bytes) {
  Cursor in(bytes);
  const auto h = in.take<Header>();
  if (std::memcmp(h.magic, magic, sizeof magic) != 0 || (h.held & ~7u) != 0)
    throw Error(ErrorKind::bad_input, "model transfer has no valid header");
  const bool colors = h.held & bit_colors, texcoords = h.held & bit_texcoords,
             normals = h.held & bit_normals;
  const std::uint64_t per_vertex = sizeof(Model::Point) + (colors ? sizeof(Model::Color) : 0) +
                                   (texcoords ? sizeof(Model::TexCoord2D) : 0) +
                                   (normals ? sizeof(Model::Normal) : 0);
  const std::uint64_t per_triangle = 3 * sizeof(std::uint32_t);
  // Both counts are bounded by the bytes that are there before they are multiplied.
  if (h.vertices > in.left() / per_vertex || h.triangles > in.left() / per_triangle ||
      h.vertices * per_vertex + h.triangles * per_triangle != in.left())
    throw Error(ErrorKind::bad_input, "model transfer counts do not match its size");

  Model m;
  if (colors) m.request_vertex_colors();
  if (texcoords) m.request_vertex_texcoords2D();
  m.request_vertex_normals();
  m.request_face_normals();
  m.reserve(h.vertices, 3 * h.triangles, h.triangles);
  for (std::uint64_t i = 0; i < h.vertices; ++i) {
    const auto v = m.add_vertex(in.take<Model::Point>());
    if (colors) m.set_color(v, in.take<Model::Color>());
    if (texcoords) m.set_texcoord2D(v, in.take<Model::TexCoord2D>());
    if (normals) m.set_normal(v, in.take<Model::Normal>());
  }
  for (std::uint64_t i = 0; i < h.triangles; ++i) {
    std::uint32_t idx[3];
    for (auto& k : idx) k = in.take<std::uint32_t>();
    if (idx[0] >= h.vertices || idx[1] >= h.vertices || idx[2] >= h.vertices)
      throw Error(ErrorKind::bad_input, "model transfer has a face beyond its vertices");
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2]) continue;
    m.add_face(Model::VertexHandle(static_cast<int>(idx[0])),
               Model::VertexHandle(static_cast<int>(idx[1])),
               Model::VertexHandle(static_cast<int>(idx[2])));
  }
  if (normals) {
    m.update_face_normals();
  } else {
    m.update_normals();
  }
  return m;
}

}  // namespace shadescan
