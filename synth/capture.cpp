#include "synth/capture.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "base/hash.hpp"
#include "base/text.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {
namespace {

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

void check(const KioskCapture& k) {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0; };
  if (bad(k.lamp_tilt_deg) || k.lamp_tilt_deg > 25)
    throw Error(ErrorKind::usage, "lamp tilt must be 0..25 degrees");
  if (!std::isfinite(k.lamp_azimuth_deg)) throw Error(ErrorKind::usage, "lamp azimuth not finite");
  if (bad(k.ambient) || k.ambient > 1 || bad(k.specular) || bad(k.shininess) || bad(k.falloff) ||
      k.falloff >= 1 || bad(k.vignetting) || k.vignetting >= 1 || bad(k.texture) ||
      k.texture >= 0.5 || bad(k.noise_sigma) || bad(k.contact) || k.contact > 1 ||
      bad(k.penumbra_px) || k.penumbra_px > 50)
    throw Error(ErrorKind::usage, "kiosk capture amounts must be finite, >= 0 and below 1");
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(k.paper[c]) || k.paper[c] <= 0 || k.paper[c] > 1)
      throw Error(ErrorKind::usage, "paper reflectance must be in (0, 1]");
  if (k.jpeg_quality < 0 || k.jpeg_quality > 100)
    throw Error(ErrorKind::usage, "JPEG quality must be 0..100");
}

// Smooth random variation, mean 1, +-amplitude: a coarse random grid blown up by bicubic
// interpolation (paper texture and uneven light have no sharp detail).
cv::Mat low_frequency(cv::Size size, double amplitude, cv::RNG& rng) {
  cv::Mat coarse(6, 8, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, -amplitude, amplitude);
  cv::Mat out;
  cv::resize(coarse, out, size, 0, 0, cv::INTER_CUBIC);
  return out + 1.0;
}

// The camera's gain at each pixel: the lamp's spot (off-centre, towards the lamp) falling off
// quadratically, lens vignetting (quadratic in the distance from the centre).
cv::Mat illumination_gain(cv::Size size, const KioskCapture& k) {
  const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  const double a = radians(k.lamp_azimuth_deg);
  const double sx = cx + 0.35 * size.width * std::cos(a),
               sy = cy + 0.35 * size.height * std::sin(a);
  double far2 = 0;
  for (const double x : {0.0, size.width - 1.0})
    for (const double y : {0.0, size.height - 1.0})
      far2 = std::max(far2, (x - sx) * (x - sx) + (y - sy) * (y - sy));
  const double corner2 = cx * cx + cy * cy;
  cv::Mat gain(size, CV_32F);
  for (int row = 0; row < size.height; ++row) {
    auto* g = gain.ptr<float>(row);
    for (int col = 0; col < size.width; ++col) {
      const double d2 = (col - sx) * (col - sx) + (row - sy) * (row - sy);
      const double r2 = (col - cx) * (col - cx) + (row - cy) * (row - cy);
      g[col] = static_cast<float>((1 - k.falloff * d2 / far2) * (1 - k.vignetting * r2 / corner2));
    }
  }
  return gain;
}

}  // namespace

const std::vector<std::string>& paper_names() {
  static const std::vector<std::string> names{"light-grey", "pale-blue", "off-white"};
  return names;
}

cv::Vec3d paper_colour(const std::string& name) {
  if (name == "light-grey") return {0.78, 0.78, 0.78};
  if (name == "pale-blue") return {0.90, 0.82, 0.72};  // BGR: more blue than red
  if (name == "off-white") return {0.82, 0.90, 0.93};  // warm
  throw Error(ErrorKind::usage, "unknown paper '" + name + "'");
}

KioskCapture kiosk_for(const std::string& scene_name, int variant) {
  Fnv1a h;
  h.add(scene_name);
  if (variant != 0) h.add("#" + std::to_string(variant));
  const std::uint64_t seed = h.value();
  cv::RNG rng(seed);
  KioskCapture k;
  k.paper = paper_colour(paper_names()[seed % paper_names().size()]);
  k.lamp_tilt_deg = rng.uniform(10.0, 25.0);
  k.lamp_azimuth_deg = rng.uniform(0.0, 360.0);
  k.falloff = rng.uniform(0.12, 0.30);
  k.vignetting = rng.uniform(0.10, 0.25);
  k.seed = seed;
  return k;
}

namespace {

// Each part of a kiosk capture and how it is switched off; the names are kiosk_part_names().
struct KioskPart {
  const char* name;
  void (*off)(KioskCapture&);
};

const std::vector<KioskPart>& kiosk_parts() {
  static const std::vector<KioskPart> parts = {
      {"tilt", [](KioskCapture& k) { k.lamp_tilt_deg = 0; }},
      // The share of the ambient an object's foot hides goes with it: none is left to hide.
      {"ambient", [](KioskCapture& k) { k.ambient = k.contact = 0; }},
      {"contact", [](KioskCapture& k) { k.contact = 0; }},
      {"specular", [](KioskCapture& k) { k.specular = 0; }},
      {"falloff", [](KioskCapture& k) { k.falloff = 0; }},
      {"vignetting", [](KioskCapture& k) { k.vignetting = 0; }},
      {"texture", [](KioskCapture& k) { k.texture = 0; }},
      {"noise", [](KioskCapture& k) { k.noise_sigma = 0; }},
      {"jpeg", [](KioskCapture& k) { k.jpeg_quality = 0; }},
  };
  return parts;
}

}  // namespace

const std::vector<std::string>& kiosk_part_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const KioskPart& part : kiosk_parts()) out.emplace_back(part.name);
    return out;
  }();
  return names;
}

KioskCapture without(KioskCapture k, const std::vector<std::string>& parts) {
  for (const std::string& name : parts) {
    const auto& all = kiosk_parts();
    const auto part =
        std::find_if(all.begin(), all.end(), [&](const KioskPart& p) { return name == p.name; });
    if (part == all.end())
      throw Error(ErrorKind::usage,
                  "unknown kiosk part '" + name + "' (known: " + join(kiosk_part_names()) + ")");
    part->off(k);
  }
  return k;
}

void check_paper_share(double share) {
  if (!(share > 0 && share <= max_paper_share))
    throw Error(ErrorKind::usage, "the paper-colour share must be in (0, 1.25]");
}

Scene in_paper_colour(const Scene& scene, const KioskCapture& kiosk, double share) {
  check_paper_share(share);
  Scene out = scene;
  out.albedo = scene.albedo.clone();
  const cv::Vec3f paint(static_cast<float>(std::min(1.0, kiosk.paper[0] * share)),
                        static_cast<float>(std::min(1.0, kiosk.paper[1] * share)),
                        static_cast<float>(std::min(1.0, kiosk.paper[2] * share)));
  out.albedo.setTo(cv::Scalar(paint[0], paint[1], paint[2]), scene.mask);
  return out;
}

cv::Vec3d lamp_direction(const KioskCapture& k) {
  const double t = radians(k.lamp_tilt_deg), a = radians(k.lamp_azimuth_deg);
  return {std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t)};
}

cv::Mat cast_shadow(const cv::Mat& depth, double tilt_deg, double azimuth_deg) {
  if (depth.type() != CV_32F) throw Error(ErrorKind::usage, "cast_shadow: depth must be CV_32F");
  cv::Mat shadow = cv::Mat::zeros(depth.size(), CV_8U);
  const double t = radians(tilt_deg);
  if (std::sin(t) < 1e-6) return shadow;  // a lamp on the axis casts no visible shadow
  const double a = radians(azimuth_deg);
  const double dx = std::cos(a), dy = std::sin(a);  // towards the lamp, one px a step
  const double rise = std::cos(t) / std::sin(t);    // the ray's height gain per px
  double top = 0;
  cv::minMaxLoc(depth, nullptr, &top);
  for (int row = 0; row < depth.rows; ++row) {
    const auto* z = depth.ptr<float>(row);
    auto* s = shadow.ptr<unsigned char>(row);
    for (int col = 0; col < depth.cols; ++col) {
      const double z0 = z[col];
      const int steps = static_cast<int>(std::ceil((top - z0) / rise));
      for (int i = 1; i <= steps; ++i) {
        const int x = static_cast<int>(std::lround(col + i * dx));
        const int y = static_cast<int>(std::lround(row + i * dy));
        if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) break;
        // Half a px of slack: a surface does not shadow itself through its own sampling.
        if (depth.at<float>(y, x) > z0 + i * rise + 0.5) {
          s[col] = 255;
          break;
        }
      }
    }
  }
  return shadow;
}

Scene kiosk_capture(const Scene& clean, const KioskCapture& k) {
  check(k);
  if (clean.normal.size() != clean.depth.size() || clean.normal.type() != CV_32FC3 ||
      clean.mask.size() != clean.depth.size() || clean.mask.type() != CV_8U ||
      clean.albedo.size() != clean.depth.size() || clean.albedo.type() != CV_32FC3)
    throw Error(ErrorKind::usage, "kiosk capture: the scene lacks its normal, mask or albedo");
  const cv::Size size = clean.depth.size();
  cv::RNG rng(k.seed);
  const cv::Mat paper_texture = low_frequency(size, k.texture, rng);
  const cv::Mat gain = illumination_gain(size, k);
  // A lamp is not a point: its shadow's edge is soft (a penumbra of a few px).
  cv::Mat shadow;
  cast_shadow(clean.depth, k.lamp_tilt_deg, k.lamp_azimuth_deg)
      .convertTo(shadow, CV_32F, 1 / 255.0);
  if (k.penumbra_px > 0) cv::GaussianBlur(shadow, shadow, {0, 0}, k.penumbra_px);
  // Where an object meets the backdrop, the object hides part of the sky from the paper: the
  // ambient light falls off towards the object's foot (a dark contact rim in every photograph).
  cv::Mat to_object;
  cv::distanceTransform(255 - clean.mask, to_object, cv::DIST_L2, 3);
  const double contact_px = 0.03 * std::min(size.width * 0.75, double(size.height));

  const cv::Vec3d light = lamp_direction(k);
  const cv::Vec3d half = cv::normalize(light + cv::Vec3d(0, 0, 1));
  // Exposure: the unshadowed paper facing the camera comes out at about 225 of 255 before
  // fall-off, as an auto-exposed camera sets it.
  const double paper_peak = std::max({k.paper[0], k.paper[1], k.paper[2]});
  const double exposure = 0.88 / (paper_peak * (k.ambient + (1 - k.ambient) * light[2]));

  // Every map its own: a copy of a Scene shares its cv::Mat buffers, and create() on a shared
  // buffer of the same size would write the kiosk's picture into the clean scene.
  Scene out;
  out.name = clean.name;
  out.depth = clean.depth.clone();
  out.mask = clean.mask.clone();
  out.normal = clean.normal.clone();
  out.albedo = clean.albedo.clone();
  out.image = cv::Mat(size, CV_8UC3);
  out.shading = cv::Mat(size, CV_32F);
  cv::Mat radiance(size, CV_32FC3);
  for (int row = 0; row < size.height; ++row) {
    const auto* n = clean.normal.ptr<cv::Vec3f>(row);
    const auto* m = clean.mask.ptr<unsigned char>(row);
    const auto* sh = shadow.ptr<float>(row);
    const auto* dist = to_object.ptr<float>(row);
    const auto* tex = paper_texture.ptr<float>(row);
    const auto* g = gain.ptr<float>(row);
    auto* alb = out.albedo.ptr<cv::Vec3f>(row);
    auto* light_in = out.shading.ptr<float>(row);
    auto* rad = radiance.ptr<cv::Vec3f>(row);
    for (int col = 0; col < size.width; ++col) {
      const cv::Vec3d normal(n[col]);
      const bool object = m[col] != 0;
      if (!object) {
        for (int c = 0; c < 3; ++c) alb[col][c] = static_cast<float>(k.paper[c] * tex[col]);
      }
      const double direct = (1 - sh[col]) * std::max(0.0, normal.dot(light));
      const double sky = object ? 1.0 : 1 - k.contact * std::exp(-dist[col] / contact_px);
      const double e = k.ambient * sky + (1 - k.ambient) * direct;
      light_in[col] = static_cast<float>(e);
      double highlight = 0;
      if (object && direct > 0)
        highlight =
            (1 - sh[col]) * k.specular * std::pow(std::max(0.0, normal.dot(half)), k.shininess);
      for (int c = 0; c < 3; ++c)
        rad[col][c] = static_cast<float>(255.0 * g[col] * exposure * (alb[col][c] * e + highlight));
    }
  }
  if (k.noise_sigma > 0) {
    cv::Mat noise(size, CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, k.noise_sigma);
    radiance += noise;
  }
  radiance.convertTo(out.image, CV_8UC3);  // rounds and saturates, as the sensor clips
  if (k.jpeg_quality > 0) compress_jpeg(out.image, k.jpeg_quality);
  return out;
}

}  // namespace shadescan::synth
