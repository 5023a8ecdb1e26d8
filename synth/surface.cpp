#include "synth/surface.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "base/error.hpp"

namespace shadescan::synth {

cv::Point2d frame_centre(cv::Size size) {
  return {(size.width - 1) / 2.0, (size.height - 1) / 2.0};
}

// Scenes are laid out for a 4:3 frame: u is the height of the largest 4:3 rectangle that fits.
double scene_unit(cv::Size size) { return std::min(size.width * 0.75, double(size.height)); }

namespace {

// White: brighter than any object's rim, so the silhouette has contrast all the way round.
const cv::Vec3d backdrop_albedo{1, 1, 1};

}  // namespace

void add_noise(cv::Mat& image, double sigma, std::uint64_t seed) {
  cv::Mat noise(image.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat noisy;
  image.convertTo(noisy, CV_32FC3);
  noisy += noise;
  noisy.convertTo(image, CV_8UC3);  // rounds and saturates to 0..255
}

void compress_jpeg(cv::Mat& image, int quality) {
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
  image = cv::imdecode(jpeg, cv::IMREAD_COLOR);
}

void apply_sensor(cv::Mat& image, const SceneOptions& options) {
  if (options.noise_sigma > 0) add_noise(image, options.noise_sigma, options.noise_seed);
  if (options.jpeg_quality > 0) compress_jpeg(image, options.jpeg_quality);
}

void check_options(const SceneOptions& options) {
  const cv::Size s = options.size;
  if (s.width < min_side || s.width > max_side || s.height < min_side || s.height > max_side) {
    throw Error(ErrorKind::usage, "scene size " + std::to_string(s.width) + "x" +
                                      std::to_string(s.height) + ": each side must be in " +
                                      std::to_string(min_side) + ".." + std::to_string(max_side));
  }
  if (!std::isfinite(options.noise_sigma) || options.noise_sigma < 0) {
    throw Error(ErrorKind::usage, "noise must be a finite number >= 0");
  }
  if (options.jpeg_quality < 0 || options.jpeg_quality > 100) {
    throw Error(ErrorKind::usage, "JPEG quality must be 0 (none) or 1..100");
  }
  if (!std::isfinite(options.offset.x) || !std::isfinite(options.offset.y)) {
    throw Error(ErrorKind::usage, "offset must be finite");
  }
}

Scene render(std::string name, const SceneOptions& options, const Surface& surface) {
  check_options(options);
  const cv::Size size = options.size;
  Scene scene;
  scene.name = std::move(name);
  scene.image.create(size, CV_8UC3);
  scene.depth = cv::Mat::zeros(size, CV_32F);
  scene.mask = cv::Mat::zeros(size, CV_8U);
  scene.albedo.create(size, CV_32FC3);
  scene.shading = cv::Mat::ones(size, CV_32F);
  scene.normal.create(size, CV_32FC3);

  for (int row = 0; row < size.height; ++row) {
    auto* image = scene.image.ptr<cv::Vec3b>(row);
    auto* depth = scene.depth.ptr<float>(row);
    auto* mask = scene.mask.ptr<unsigned char>(row);
    auto* albedo = scene.albedo.ptr<cv::Vec3f>(row);
    auto* shading = scene.shading.ptr<float>(row);
    auto* normal = scene.normal.ptr<cv::Vec3f>(row);
    for (int col = 0; col < size.width; ++col) {
      const cv::Point2d at = cv::Point2d(col, row) - options.offset;
      std::optional<SurfacePoint> point = surface(at);
      // The float test keeps mask == (depth > 0) exact even for heights that underflow a float.
      if (point && static_cast<float>(point->height.z) > 0.0f) {
        const Height& h = point->height;
        // Light at the camera: cos(theta) = n.(0,0,1) for n = (-dz/dx, -dz/dy, 1) / |...|.
        const double n_z = 1.0 / std::sqrt(1.0 + h.dz_dx * h.dz_dx + h.dz_dy * h.dz_dy);
        depth[col] = static_cast<float>(h.z);
        mask[col] = 255;
        shading[col] = static_cast<float>(n_z);
        normal[col] = cv::Vec3f(static_cast<float>(-h.dz_dx * n_z),
                                static_cast<float>(-h.dz_dy * n_z), static_cast<float>(n_z));
        albedo[col] = point->albedo;
        for (int c = 0; c < 3; ++c) {
          image[col][c] = cv::saturate_cast<unsigned char>(255.0 * point->albedo[c] * n_z);
        }
      } else {
        albedo[col] = backdrop_albedo;
        normal[col] = cv::Vec3f(0, 0, 1);
        for (int c = 0; c < 3; ++c) {
          image[col][c] = cv::saturate_cast<unsigned char>(255.0 * backdrop_albedo[c]);
        }
      }
    }
  }
  apply_sensor(scene.image, options);
  return scene;
}

}  // namespace shadescan::synth
