#include "color_sfs.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "albedo.hpp"
#include "eikonal.hpp"

namespace shadescan {

cv::Mat value_image(const cv::Mat& bgr) {
  std::vector<cv::Mat> ch;
  cv::split(bgr, ch);
  cv::Mat v = cv::max(cv::max(ch[0], ch[1]), ch[2]);
  cv::Mat out;
  v.convertTo(out, CV_32F, 1.0 / 255);
  return out;
}

cv::Mat shading_image(const cv::Mat& value, const cv::Mat& mask, const Materials& materials,
                      const std::vector<double>& albedo, double min_shading) {
  cv::Mat s(value.size(), CV_32F, cv::Scalar(1));
  for (int y = 0; y < value.rows; ++y) {
    const auto* v = value.ptr<float>(y);
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* l = materials.label.ptr<unsigned char>(y);
    auto* out = s.ptr<float>(y);
    for (int x = 0; x < value.cols; ++x) {
      if (m[x] == 0) continue;
      out[x] = static_cast<float>(std::clamp(v[x] / albedo[l[x]], min_shading, 1.0));
    }
  }
  return s;
}

cv::Mat rim_seeds(const cv::Mat& shading, const cv::Mat& mask, double rim_shading) {
  cv::Mat parts;
  const int count = cv::connectedComponents(mask, parts, 4, CV_32S);
  cv::Mat seeds = cv::Mat::zeros(mask.size(), CV_8U);
  std::vector<char> has_rim(static_cast<std::size_t>(count), 0);
  const int w = mask.cols, h = mask.rows;
  auto outside_neighbours = [&](int x, int y, auto&& visit) {
    const cv::Point around[] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const cv::Point& q : around) {
      if (q.x >= 0 && q.y >= 0 && q.x < w && q.y < h && mask.at<unsigned char>(q) == 0) visit(q);
    }
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (mask.at<unsigned char>(y, x) == 0 || shading.at<float>(y, x) >= rim_shading) continue;
      outside_neighbours(x, y, [&](cv::Point q) {
        seeds.at<unsigned char>(q) = 255;
        has_rim[static_cast<std::size_t>(parts.at<int>(y, x))] = 1;
      });
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (mask.at<unsigned char>(y, x) == 0) continue;
      const int part = parts.at<int>(y, x);
      if (has_rim[static_cast<std::size_t>(part)]) continue;
      bool boundary = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      outside_neighbours(x, y, [&](cv::Point q) {
        seeds.at<unsigned char>(q) = 255;
        boundary = false;
      });
      // A part that fills the frame to its edge has its edge pixels as seeds.
      if (boundary) seeds.at<unsigned char>(y, x) = 255;
    }
  }
  return seeds;
}

ShadingDepth color_sfs(const cv::Mat& bgr, const cv::Mat& mask, const Params& params) {
  ShadingDepth out;
  MaterialOptions options;
  options.max_materials = params.sfs_materials;
  options.tolerance = params.sfs_chroma_tolerance;
  options.samples = params.kmeans_samples;
  options.seed = params.kmeans_seed;
  out.materials = segment_materials(bgr, mask, options);
  const cv::Mat value = value_image(bgr);
  out.albedo = material_albedo(value, mask, out.materials, params.sfs_albedo_percentile);
  out.shading = shading_image(value, mask, out.materials, out.albedo, params.sfs_min_shading);

  cv::Mat grid_shading = out.shading, grid_mask = mask;
  const int f = params.sfs_downsample;
  if (f > 1) {
    // Area averages of S over object pixels only, so that the backdrop's S = 1 does not flatten
    // the rim; a coarse cell is object when most of it is.
    const cv::Size small((mask.cols + f - 1) / f, (mask.rows + f - 1) / f);
    cv::Mat inside, weighted, cover;
    mask.convertTo(inside, CV_32F, 1.0 / 255);
    cv::resize(out.shading.mul(inside), weighted, small, 0, 0, cv::INTER_AREA);
    cv::resize(inside, cover, small, 0, 0, cv::INTER_AREA);
    grid_shading = weighted / cv::max(cover, 1e-6);
    grid_mask = cover > 0.5;
  }
  cv::Mat speed(grid_shading.size(), CV_32F);
  for (int y = 0; y < speed.rows; ++y) {
    const auto* s = grid_shading.ptr<float>(y);
    auto* v = speed.ptr<float>(y);
    for (int x = 0; x < speed.cols; ++x) {
      const double c = std::clamp(static_cast<double>(s[x]), params.sfs_min_shading, 1.0);
      v[x] = static_cast<float>(std::sqrt(1.0 / (c * c) - 1.0));
    }
  }
  const cv::Mat seeds = rim_seeds(grid_shading, grid_mask, params.sfs_rim_shading);
  out.depth = fast_marching(speed, grid_mask, seeds, f);
  return out;
}

double sample_depth(const cv::Mat& depth, cv::Point p, int downsample) {
  if (downsample <= 1) return depth.at<float>(p);
  // Pixel centres: full-res p covers [p, p + 1), its centre is at (p + 0.5) / f in grid units.
  const double gx = (p.x + 0.5) / downsample - 0.5, gy = (p.y + 0.5) / downsample - 0.5;
  const int x0 = std::clamp(static_cast<int>(std::floor(gx)), 0, depth.cols - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(gy)), 0, depth.rows - 1);
  const int x1 = std::min(x0 + 1, depth.cols - 1), y1 = std::min(y0 + 1, depth.rows - 1);
  const double tx = std::clamp(gx - x0, 0.0, 1.0), ty = std::clamp(gy - y0, 0.0, 1.0);
  const double top = (1 - tx) * depth.at<float>(y0, x0) + tx * depth.at<float>(y0, x1);
  const double bottom = (1 - tx) * depth.at<float>(y1, x0) + tx * depth.at<float>(y1, x1);
  return (1 - ty) * top + ty * bottom;
}

}  // namespace shadescan
