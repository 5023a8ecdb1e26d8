#include "synth/mesh_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "base/error.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {
namespace {

// BGR reflectances of paints a figurine is painted with; none darker than 0.25, so that every
// part of the object still shades visibly.
const cv::Vec3d palette[] = {
    {0.20, 0.35, 0.60},  // brown
    {0.70, 0.85, 0.90},  // cream
    {0.15, 0.15, 0.75},  // red
    {0.25, 0.60, 0.30},  // green
    {0.75, 0.45, 0.20},  // blue
    {0.20, 0.65, 0.80},  // ochre
};

cv::Matx33d rotation(const MeshPose& pose) {
  const double a = pose.turn_deg * std::numbers::pi / 180;
  const double b = pose.tilt_deg * std::numbers::pi / 180;
  const cv::Matx33d turn(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
  const cv::Matx33d tilt(1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b));
  // Mesh y up -> picture rows down: (x, y, z) -> (x, -y, z), applied to points and normals alike
  // (an orthogonal map keeps outward normals outward).
  const cv::Matx33d to_picture(1, 0, 0, 0, -1, 0, 0, 0, 1);
  return to_picture * tilt * turn;
}

}  // namespace

Scene mesh_scene(std::string name, const TriangleMesh& mesh, const MeshPose& pose, int paints,
                 std::uint64_t seed, const SceneOptions& options) {
  check_options(options);
  if (mesh.points.empty() || mesh.faces.empty())
    throw Error(ErrorKind::usage, "mesh scene " + name + ": the mesh is empty");
  if (paints < 1 || paints > static_cast<int>(std::size(palette)))
    throw Error(ErrorKind::usage, "mesh scene " + name + ": paints must be 1..6");
  for (const auto& q : mesh.points)
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
      throw Error(ErrorKind::usage, "mesh scene " + name + ": a point is not finite");
  const int n = static_cast<int>(mesh.points.size());
  for (const auto& f : mesh.faces)
    for (const int i : f)
      if (i < 0 || i >= n)
        throw Error(ErrorKind::usage, "mesh scene " + name + ": a face names a missing point");

  // Normals per face corner: the area-weighted normals of the faces around the corner's vertex
  // that bend less than 45 deg from this face. A smooth surface shades smoothly across its
  // triangles, a crease (a cube's edge, a horn's ridge) stays sharp.
  std::vector<cv::Vec3d> face_normal(mesh.faces.size());
  std::vector<std::vector<int>> around(mesh.points.size());
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const auto& f = mesh.faces[fi];
    face_normal[fi] =
        (mesh.points[f[1]] - mesh.points[f[0]]).cross(mesh.points[f[2]] - mesh.points[f[0]]);
    for (const int i : f) around[static_cast<std::size_t>(i)].push_back(static_cast<int>(fi));
  }
  const double crease = std::cos(45 * std::numbers::pi / 180);
  std::vector<std::array<cv::Vec3d, 3>> corner(mesh.faces.size());
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const cv::Vec3d own = face_normal[fi];
    const double own_len = cv::norm(own);
    for (int k = 0; k < 3; ++k) {
      cv::Vec3d sum(0, 0, 0);
      for (const int g : around[static_cast<std::size_t>(mesh.faces[fi][k])]) {
        const cv::Vec3d other = face_normal[static_cast<std::size_t>(g)];
        const double len = cv::norm(other);
        if (own_len > 0 && len > 0 && own.dot(other) >= crease * own_len * len) sum += other;
      }
      corner[fi][k] = sum;
    }
  }
  // Paints: each face takes the paint of the nearest of `paints` points drawn from the mesh.
  cv::RNG rng(seed);
  std::vector<cv::Vec3d> centres;
  std::vector<int> paint_of(static_cast<std::size_t>(paints));
  for (int p = 0; p < paints; ++p) {
    centres.push_back(mesh.points[static_cast<std::size_t>(rng.uniform(0, n))]);
    paint_of[p] =
        (static_cast<int>(seed % std::size(palette)) + p) % static_cast<int>(std::size(palette));
  }

  const cv::Matx33d r = rotation(pose);
  for (auto& c : corner)
    for (auto& n : c) n = r * n;
  std::vector<cv::Vec3d> p(mesh.points.size());
  cv::Vec3d lo(std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
               std::numeric_limits<double>::max());
  cv::Vec3d hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = r * mesh.points[i];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[i][c]);
      hi[c] = std::max(hi[c], p[i][c]);
    }
  }
  const cv::Size size = options.size;
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-12});
  const double scale = 0.8 * scene_unit(size) / span;
  const cv::Point2d centre = frame_centre(size) + options.offset;
  for (auto& q : p) {
    q = cv::Vec3d(centre.x + (q[0] - (lo[0] + hi[0]) / 2) * scale,
                  centre.y + (q[1] - (lo[1] + hi[1]) / 2) * scale, (q[2] - lo[2]) * scale);
  }

  // Z-buffer: the nearest surface (largest z) at each pixel centre, with the face and its
  // barycentric weights there.
  cv::Mat top(size, CV_64F, cv::Scalar(-1));
  cv::Mat face_at(size, CV_32S, cv::Scalar(-1));
  cv::Mat weights(size, CV_64FC3);
  for (std::size_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const auto& f = mesh.faces[fi];
    const cv::Vec3d &a = p[f[0]], &b = p[f[1]], &c = p[f[2]];
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (std::abs(area) < 1e-12) continue;  // edge-on: covers no pixel centre
    // Clamped to the frame before the casts: a point far outside (a huge offset) is no int.
    const auto px = [](double v, int hi) { return std::clamp(v, -1.0, static_cast<double>(hi)); };
    const int x0 = static_cast<int>(std::ceil(px(std::min({a[0], b[0], c[0]}), size.width))),
              x1 = static_cast<int>(std::floor(px(std::max({a[0], b[0], c[0]}), size.width))),
              y0 = static_cast<int>(std::ceil(px(std::min({a[1], b[1], c[1]}), size.height))),
              y1 = static_cast<int>(std::floor(px(std::max({a[1], b[1], c[1]}), size.height)));
    for (int y = std::max(0, y0); y <= std::min(size.height - 1, y1); ++y) {
      for (int x = std::max(0, x0); x <= std::min(size.width - 1, x1); ++x) {
        const double wa = ((b[0] - x) * (c[1] - y) - (c[0] - x) * (b[1] - y)) / area;
        const double wb = ((c[0] - x) * (a[1] - y) - (a[0] - x) * (c[1] - y)) / area;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double z = wa * a[2] + wb * b[2] + wc * c[2];
        if (z > top.at<double>(y, x)) {
          top.at<double>(y, x) = z;
          face_at.at<int>(y, x) = static_cast<int>(fi);
          weights.at<cv::Vec3d>(y, x) = cv::Vec3d(wa, wb, wc);
        }
      }
    }
  }

  // Outward normals face the camera where the surface is seen: a mesh wound the other way has
  // them all pointing in, which shows as a majority facing away.
  double facing = 0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const int fi = face_at.at<int>(y, x);
      if (fi < 0) continue;
      const auto& c = corner[static_cast<std::size_t>(fi)];
      const cv::Vec3d w = weights.at<cv::Vec3d>(y, x);
      facing += w[0] * c[0][2] + w[1] * c[1][2] + w[2] * c[2][2] > 0 ? 1 : -1;
    }
  const double flip = facing < 0 ? -1 : 1;

  Scene scene;
  scene.name = std::move(name);
  scene.image = cv::Mat(size, CV_8UC3, cv::Scalar(255, 255, 255));
  scene.depth = cv::Mat::zeros(size, CV_32F);
  scene.mask = cv::Mat::zeros(size, CV_8U);
  scene.albedo = cv::Mat(size, CV_32FC3, cv::Scalar(1, 1, 1));
  scene.shading = cv::Mat::ones(size, CV_32F);
  scene.normal = cv::Mat(size, CV_32FC3, cv::Scalar(0, 0, 1));
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const int fi = face_at.at<int>(y, x);
      if (fi < 0) continue;
      const auto& f = mesh.faces[static_cast<std::size_t>(fi)];
      const cv::Vec3d w = weights.at<cv::Vec3d>(y, x);
      const auto& c = corner[static_cast<std::size_t>(fi)];
      cv::Vec3d nv = flip * (w[0] * c[0] + w[1] * c[1] + w[2] * c[2]);
      const double len = cv::norm(nv);
      nv = len > 0 ? nv / len : cv::Vec3d(0, 0, 1);
      if (nv[2] < 0) nv[2] = 0;  // at the outline interpolation may tip a normal just past it
      nv = cv::normalize(nv);
      // The lowest point rests on the backdrop: at least a tenth of a px, so mask == depth > 0.
      const double height = std::max(top.at<double>(y, x), 0.1);
      const cv::Vec3d centroid = (mesh.points[f[0]] + mesh.points[f[1]] + mesh.points[f[2]]) / 3;
      int nearest = 0;
      for (int k = 1; k < paints; ++k)
        if (cv::norm(centroid - centres[k]) < cv::norm(centroid - centres[nearest])) nearest = k;
      const cv::Vec3d albedo = palette[paint_of[nearest]];
      scene.depth.at<float>(y, x) = static_cast<float>(height);
      scene.mask.at<unsigned char>(y, x) = 255;
      scene.albedo.at<cv::Vec3f>(y, x) = albedo;
      scene.shading.at<float>(y, x) = static_cast<float>(nv[2]);
      scene.normal.at<cv::Vec3f>(y, x) = nv;
      for (int ch = 0; ch < 3; ++ch)
        scene.image.at<cv::Vec3b>(y, x)[ch] =
            cv::saturate_cast<unsigned char>(255.0 * albedo[ch] * nv[2]);
    }
  }
  apply_sensor(scene.image, options);
  return scene;
}

}  // namespace shadescan::synth
