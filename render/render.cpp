#include "render/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "base/error.hpp"

namespace shadescan::render {
namespace {

cv::Matx33d rotation(View view) {
  auto about_y = [](double deg) {
    const double a = deg * CV_PI / 180, c = std::cos(a), s = std::sin(a);
    return cv::Matx33d(c, 0, s, 0, 1, 0, -s, 0, c);
  };
  auto about_x = [](double deg) {
    const double a = deg * CV_PI / 180, c = std::cos(a), s = std::sin(a);
    return cv::Matx33d(1, 0, 0, 0, c, -s, 0, s, c);
  };
  switch (view) {
    case View::front:
      return cv::Matx33d::eye();
    case View::side:
      return about_y(-90);
    case View::iso:
      return about_x(25) * about_y(-35);
  }
  return cv::Matx33d::eye();
}

}  // namespace

View parse_view(std::string_view name) {
  if (name == "front") return View::front;
  if (name == "side") return View::side;
  if (name == "iso") return View::iso;
  throw Error(ErrorKind::usage, "view '" + std::string(name) + "' is not front, side or iso");
}

cv::Mat render_model(const Model& model, View view, cv::Size size) {
  if (size.width < 16 || size.height < 16) {
    throw Error(ErrorKind::bad_input, "render size must be at least 16x16");
  }
  if (model.n_faces() == 0) throw Error(ErrorKind::bad_input, "the model has no face to render");

  const cv::Matx33d rot = rotation(view);
  std::vector<cv::Vec3d> p(model.n_vertices());
  cv::Vec3d lo(std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), 0);
  cv::Vec3d hi(-lo[0], -lo[1], 0);
  for (const auto v : model.vertices()) {
    const auto& q = model.point(v);
    const cv::Vec3d r = rot * cv::Vec3d(q[0], q[1], q[2]);
    if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || !std::isfinite(r[2])) {
      throw Error(ErrorKind::bad_input, "the model has a vertex that is not a finite point");
    }
    p[static_cast<std::size_t>(v.idx())] = r;
    for (int i = 0; i < 2; ++i) {
      lo[i] = std::min(lo[i], r[i]);
      hi[i] = std::max(hi[i], r[i]);
    }
  }
  const double margin = 0.05;
  const double extent = std::max({(hi[0] - lo[0]) / (size.width * (1 - 2 * margin)),
                                  (hi[1] - lo[1]) / (size.height * (1 - 2 * margin)), 1e-9});
  const double scale = 1 / extent;
  const cv::Point2d centre((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2);
  // Model y points up; picture rows point down.
  auto to_screen = [&](const cv::Vec3d& r) {
    return cv::Vec3d(size.width / 2.0 + (r[0] - centre.x) * scale,
                     size.height / 2.0 - (r[1] - centre.y) * scale, r[2]);
  };

  cv::Mat image(size, CV_8UC3, cv::Scalar(235, 235, 235));
  cv::Mat zbuf(size, CV_64F, cv::Scalar(-std::numeric_limits<double>::infinity()));
  const bool colours = model.has_vertex_colors();
  for (const auto f : model.faces()) {
    std::array<cv::Vec3d, 3> s;
    std::array<cv::Vec3d, 3> world;
    std::array<cv::Vec3d, 3> bgr;
    int i = 0;
    for (const auto v : model.fv_range(f)) {
      if (i == 3) break;
      world[i] = p[static_cast<std::size_t>(v.idx())];
      s[i] = to_screen(world[i]);
      if (colours) {
        const auto& c = model.color(v);  // RGB
        bgr[i] = cv::Vec3d(c[2], c[1], c[0]);
      } else {
        bgr[i] = cv::Vec3d(200, 200, 200);
      }
      ++i;
    }
    if (i < 3) continue;
    // A headlight from the viewer, both sides lit, with some ambient so that grazing faces show.
    cv::Vec3d n = (world[1] - world[0]).cross(world[2] - world[0]);
    const double len = cv::norm(n);
    const double light = len > 0 ? 0.25 + 0.75 * std::abs(n[2]) / len : 0.25;

    const double area =
        (s[1][0] - s[0][0]) * (s[2][1] - s[0][1]) - (s[2][0] - s[0][0]) * (s[1][1] - s[0][1]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({s[0][0], s[1][0], s[2][0]}))));
    const int x1 = std::min(size.width - 1,
                            static_cast<int>(std::ceil(std::max({s[0][0], s[1][0], s[2][0]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({s[0][1], s[1][1], s[2][1]}))));
    const int y1 = std::min(size.height - 1,
                            static_cast<int>(std::ceil(std::max({s[0][1], s[1][1], s[2][1]}))));
    for (int y = y0; y <= y1; ++y) {
      auto* row = image.ptr<cv::Vec3b>(y);
      auto* depth = zbuf.ptr<double>(y);
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        // Barycentric weights from the signed areas of the sub-triangles.
        const double w0 =
            ((s[1][0] - px) * (s[2][1] - py) - (s[2][0] - px) * (s[1][1] - py)) / area;
        const double w1 =
            ((s[2][0] - px) * (s[0][1] - py) - (s[0][0] - px) * (s[2][1] - py)) / area;
        const double w2 = 1 - w0 - w1;
        // A little slack on the edges closes the pinholes rounding leaves between neighbours.
        constexpr double kSlack = -1e-9;
        if (w0 < kSlack || w1 < kSlack || w2 < kSlack) continue;
        const double z = w0 * s[0][2] + w1 * s[1][2] + w2 * s[2][2];
        if (z <= depth[x]) continue;
        depth[x] = z;
        const cv::Vec3d c = (w0 * bgr[0] + w1 * bgr[1] + w2 * bgr[2]) * light;
        row[x] = cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                           cv::saturate_cast<uchar>(c[2]));
      }
    }
  }
  return image;
}

}  // namespace shadescan::render
