#include "pipeline/sfs/color_sfs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "pipeline/pixel_values.hpp"
#include "pipeline/sfs/albedo.hpp"
#include "pipeline/sfs/eikonal.hpp"
#include "pipeline/sfs/inflation.hpp"
#include "pipeline/sfs/prior_fusion.hpp"
#include "pipeline/sfs/soft_silhouette.hpp"
#include "pipeline/sfs/walls.hpp"

namespace shadescan {

cv::Mat distance_inside(const cv::Mat& mask) {
  cv::Mat out;
  cv::distanceTransform(mask, out, cv::DIST_L2, cv::DIST_MASK_PRECISE);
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

namespace {

// The rim/cliff decision of every border pixel, taken again as the majority of the kVote pixels
// either side of it along the traced outline: one stray pixel of either kind on a long stretch of
// the other (a speck of noise, a pixel of the cast shadow) does not flip the outline there.
constexpr int kVote = 3;

void vote_along_outlines(const cv::Mat& mask, cv::Mat& rim) {
  std::vector<std::vector<cv::Point>> outlines;
  cv::findContours(mask, outlines, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  cv::Mat voted = cv::Mat::zeros(mask.size(), CV_8U);  // 1: a cliff, 2: a rim
  std::vector<int> sum;
  for (const auto& line : outlines) {
    const int n = static_cast<int>(line.size());
    const int half = std::min(kVote, (n - 1) / 2);
    sum.assign(static_cast<std::size_t>(n) + 1, 0);
    for (int i = 0; i < n; ++i) sum[i + 1] = sum[i] + rim.at<unsigned char>(line[i]);
    // Rim pixels among line[from .. to], the outline closed on itself.
    auto rims = [&](int from, int to) {
      if (from < 0) return sum[to + 1] + sum[n] - sum[n + from];
      if (to >= n) return sum[n] - sum[from] + sum[to - n + 1];
      return sum[to + 1] - sum[from];
    };
    for (int i = 0; i < n; ++i) {
      const bool is_rim = 2 * rims(i - half, i + half) > 2 * half + 1;
      auto& v = voted.at<unsigned char>(line[i]);
      // A pixel two outlines pass (a neck one pixel wide) is a rim if either says so.
      v = std::max<unsigned char>(v, is_rim ? 2 : 1);
    }
  }
  // Border pixels no traced outline passed keep their own decision.
  for (int y = 0; y < rim.rows; ++y) {
    const auto* v = voted.ptr<unsigned char>(y);
    auto* r = rim.ptr<unsigned char>(y);
    for (int x = 0; x < rim.cols; ++x) {
      if (v[x] != 0) r[x] = v[x] == 2 ? 1 : 0;
    }
  }
}

}  // namespace

cv::Mat rim_seeds(const cv::Mat& shading, const cv::Mat& mask, double rim_shading,
                  const cv::Mat& distance, const cv::Vec3d& light, const cv::Mat& soft,
                  const cv::Mat& bgr) {
  cv::Mat parts;
  const int count = cv::connectedComponents(mask, parts, 4, CV_32S);
  const int w = mask.cols, h = mask.rows;
  // The object's border pixels: inside, with a 4-neighbour outside (or the frame's edge).
  cv::Mat inner;
  cv::erode(mask, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  const cv::Mat border = mask & ~inner;
  const cv::Mat inside_by = distance.empty() ? distance_inside(mask) : distance;

  cv::Mat seeds = cv::Mat::zeros(mask.size(), CV_8U);
  // Per part: its border pixels with the backdrop beside them, and how many of those are rims.
  std::vector<int> outline_pixels(static_cast<std::size_t>(count), 0);
  std::vector<int> rim_pixels(static_cast<std::size_t>(count), 0);
  auto outside = [&](cv::Point p, auto&& each) {
    const cv::Point around[] = {{p.x - 1, p.y}, {p.x + 1, p.y}, {p.x, p.y - 1}, {p.x, p.y + 1}};
    for (const cv::Point& q : around) {
      if (q.x >= 0 && q.y >= 0 && q.x < w && q.y < h && mask.at<unsigned char>(q) == 0) each(q);
    }
  };
  auto seed_outside = [&](cv::Point p) {
    bool any = false;
    outside(p, [&](cv::Point q) {
      seeds.at<unsigned char>(q) = 255;
      any = true;
    });
    return any;
  };
  // Towards an occluding rim S falls like sqrt(distance to the contour), so a few px inside it is
  // at least twice the border's; across a cliff (a cut face, a plate's edge) it hardly changes.
  // The least S a few px in, near the pixel, tells the two apart even at a corner where a cliff
  // meets a rim.
  constexpr int kProbe = 3;
  // Turned away from an oblique lamp, a rim's first pixels are all in the attached shadow, where
  // S' stays below this (kiosk draws 0 and 1: 0.2 seeded better than 0.1).
  constexpr double kAttachedShadow = 0.2;
  // Only an outline turned away from the lamp (n_out . L below this share of |L_xy|) can be in
  // the attached shadow. Near a corner the probe reaches the shadowed side round it: at the foot
  // of a vase lit from above the side, a cliff's first 8 px were taken for rims, and the march
  // from their z = 0 cost the vase 0.05 -> 0.12 with its true shading (kiosk draw 1).
  constexpr double kTurnedAway = -0.5;
  // A border pixel darker than inside may only be mixing the object with a darker backdrop (beside
  // the cast shadow at a vase's foot S read 0.57 where the face reads near 1). Beside a darker
  // backdrop the law is read one ring further in: from the second ring to the probe's (1.5 and 2.5
  // px from the edge) S rises by sqrt(2.5 / 1.5) = 1.29 at a rim, hardly at all across a cliff.
  constexpr double kRimRise = 1.5, kMixedRimRise = 1.2;
  // Chromaticity apart: a paint's own pixels scatter by 0.03 (sfs_chroma_tolerance); at 0.08 the
  // two-colour dome's shadowed foot was read as its own paint (0.024 -> 0.039, kiosk draw 0).
  constexpr double kOtherColour = 0.05;
  // Under a lamp off the axis a rim reads n_out . L, where n_out is the outline's outward normal
  // in the image plane: up to sin(tilt) on the side towards the lamp. What is left of S after
  // that part, over l_z, rises inwards as S does under the camera's lamp.
  const bool oblique = !soft.empty() && (light[0] != 0 || light[1] != 0);
  cv::Mat gx, gy;
  if (oblique) {
    cv::Sobel(soft, gx, CV_32F, 1, 0);
    cv::Sobel(soft, gy, CV_32F, 0, 1);
  }
  const double lxy = std::hypot(light[0], light[1]);
  // n_out . L / |L_xy|: 1 where the outline faces the lamp, -1 where it turns straight away.
  auto facing = [&](cv::Point p) {
    if (!oblique) return 0.0;
    const double dx = gx.at<float>(p), dy = gy.at<float>(p), len = std::hypot(dx, dy);
    return len < 1e-6 ? 0.0 : -(dx * light[0] + dy * light[1]) / (len * lxy);
  };
  const double lz = oblique ? light[2] : 1.0;
  // A 4-neighbour outside darker than the pixel (in V, as S was read) and of another colour:
  // the backdrop, not the object's own edge that the mask left out (a clean rim's last, darkest
  // pixels, read as mixed, cost the clean vase 0.049 -> 0.176).
  auto darker_outside = [&](cv::Point p) {
    if (bgr.type() != CV_8UC3 || bgr.size() != mask.size()) return false;
    bool darker = false;
    const cv::Vec3b own = bgr.at<cv::Vec3b>(p);
    const double v = hsv_value(own);
    const cv::Vec2f own_chroma = chromaticity(own);
    outside(p, [&](cv::Point q) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(q);
      darker =
          darker || (hsv_value(c) < v && cv::norm(chromaticity(c) - own_chroma) > kOtherColour);
    });
    return darker;
  };
  auto is_rim = [&](cv::Point p) {
    const double e = oblique ? std::max(0.0, facing(p) * lxy) : 0.0;
    auto camera_like = [&](cv::Point q) { return (shading.at<float>(q) - e) / lz; };
    // The least of camera_like over the pixels within `reach` of p lying lo..hi px inside; 2 if
    // there are none.
    auto ring = [&](int reach, float lo, float hi) {
      double least = 2;
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          const cv::Point q(p.x + dx, p.y + dy);
          if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h) continue;
          const float d = inside_by.at<float>(q);
          if (d >= lo && d <= hi) least = std::min(least, camera_like(q));
        }
      }
      return least;
    };
    const bool mixed = darker_outside(p);
    double here = 0;
    if (mixed) {
      here = std::max(0.0, ring(2, 1.5f, 2.5f));
    } else {
      here = std::max(0.0, camera_like(p));
      // Towards the lamp what is left at the rim is the difference of two near numbers (S and
      // its in-plane part, up to 0.42), and a pixel half on the paper adds the paper's
      // brightness: the least of the border pixels around is read instead (kiosk draws 0 and 1:
      // two-objects' shading alone 0.112 / 0.116 -> 0.095 / 0.082).
      if (oblique) here = std::min(here, std::max(0.0, ring(1, 0.5f, 1.5f)));
    }
    if (here > 1.5) return true;  // no second ring: too thin to probe, keep the rim
    if (here >= rim_shading) return false;
    const double least = ring(kProbe + 1, kProbe - 0.5f, kProbe + 1.0f);
    if (least > 1.5) return true;  // too thin to probe: keep the rim
    if (oblique && least < kAttachedShadow && facing(p) < kTurnedAway) return true;
    return least >= (mixed ? kMixedRimRise : kRimRise) * here;
  };
  std::vector<cv::Point> edge;
  cv::findNonZero(border, edge);
  cv::Mat rim = cv::Mat::zeros(mask.size(), CV_8U);
  for (const cv::Point& p : edge) rim.at<unsigned char>(p) = is_rim(p) ? 1 : 0;
  vote_along_outlines(mask, rim);
  for (const cv::Point& p : edge) {
    const auto part = static_cast<std::size_t>(parts.at<int>(p));
    if (rim.at<unsigned char>(p) != 0) {
      if (seed_outside(p)) {
        ++rim_pixels[part];
        ++outline_pixels[part];
      }
    } else {
      bool any = false;
      outside(p, [&](cv::Point) { any = true; });
      outline_pixels[part] += any ? 1 : 0;
    }
  }
  // A part whose outline is rim along less than a tenth of it is a plate or a box whose edge
  // passed the test in places: a blurred edge pixel between the paper and a flat face reads S
  // 0.44 beside 0.87 3 px in, and marched from those few seeds alone the flat face ramps up from
  // them (slope 0.2 at S 0.98). It is seeded all round, as a part with no rim is. Bodies with a
  // rim have far more (the vase lying down 0.6, domes 0.84 and up, the scanned figurines mostly
  // 0.13-0.8). Kiosk draws 0-19, sphere-plate: 0.086 -> 0.073; a twentieth 0.080; a quarter 0.073
  // and bull-1 0.206 -> 0.207.
  constexpr double kLeastRimShareForCliffs = 0.1;
  auto too_little_rim = [&](std::size_t part) {
    return rim_pixels[part] == 0 ||
           rim_pixels[part] < kLeastRimShareForCliffs * outline_pixels[part];
  };
  for (const cv::Point& p : edge) {
    if (!too_little_rim(static_cast<std::size_t>(parts.at<int>(p)))) continue;
    // A part that reaches the frame's edge with nothing outside has its edge pixels as seeds.
    if (!seed_outside(p)) seeds.at<unsigned char>(p) = 255;
  }
  return seeds;
}

namespace {

// A paint whose brightest pixels stay below ~20 of 255 levels has too few 8-bit levels for its
// shading to mean anything (black or nearly): read as shading, its noise would be slopes of up to
// 1 / sfs_min_shading. The same holds for any pixel that dark away from the silhouette: black
// print on a white or grey object has the chromaticity of its ground, so it shares its paint.
// Near the silhouette dark pixels are the rim itself, where S really is that low.
constexpr double kUnreadableAlbedo = 0.08;
constexpr float kUnreadableValue = 20.0f / 255;
constexpr float kRimWidth = 3.0f;  // px of the grid
// A pixel at the sensor's ceiling shows where the light ran out of levels, not its shading (a
// highlight, an over-exposed face).
constexpr float kSaturatedValue = 250.0f / 255;

// The shading of unreadable pixels is filled in from the readable object pixels around them, by
// normalised convolution at growing scales (a weighted mean, so it stays within the readable
// values): a black label on a vase follows the vase; an object that is black all over comes out
// flat, having shown no shape.
void fill_unreadable(cv::Mat& shading, const cv::Mat& value, const cv::Mat& mask,
                     const cv::Mat& inside_by, const Materials& materials,
                     const std::vector<double>& albedo) {
  cv::Mat unreadable = cv::Mat::zeros(mask.size(), CV_8U);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* l = materials.label.ptr<unsigned char>(y);
    const auto* v = value.ptr<float>(y);
    const auto* d = inside_by.ptr<float>(y);
    auto* u = unreadable.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0) continue;
      if (albedo[l[x]] < kUnreadableAlbedo || (v[x] < kUnreadableValue && d[x] > kRimWidth) ||
          v[x] >= kSaturatedValue) {
        u[x] = 255;
      }
    }
  }
  if (cv::countNonZero(unreadable) == 0) return;
  cv::Mat known;
  cv::bitwise_and(mask, ~unreadable, known);
  known.convertTo(known, CV_32F, 1.0 / 255);
  const cv::Mat weighted = shading.mul(known);
  cv::Mat todo = unreadable.clone();
  for (double sigma = 2; sigma <= 32 && cv::countNonZero(todo) > 0; sigma *= 2) {
    cv::Mat sum, weight;
    cv::GaussianBlur(weighted, sum, {0, 0}, sigma);
    cv::GaussianBlur(known, weight, {0, 0}, sigma);
    const cv::Mat reached = todo & (weight > 1e-3);
    cv::Mat mean = sum / cv::max(weight, 1e-6);
    mean.copyTo(shading, reached);
    todo.setTo(0, reached);
  }
  shading.setTo(1, todo);  // nothing readable within reach: flat
}

// The paper's light is a lamp at the camera and nothing else; what the rim measured departs from
// it in two ways. The ambient share is taken off here (S' = (S - a) / (1 - a)), so that S' =
// n . L. A lamp off the axis is then the march's to take (fast_marching_oblique), and the rims'
// test's (rim_seeds). Small readings are left alone: below kLeastAmbient the first rim pixels'
// own slant explains the ambient read (measured on the clean scenes, where the truth is a lamp
// at the camera), and within kLeastTilt of the axis the camera's march is kept (a threshold of
// the correction this march replaced, not measured again). And a rim that follows the law less
// closely than kRoughestLightFit (RMS of S; the scanned animals' rims, with legs, fur and folds,
// fit to 0.05-0.16, the smooth scenes' to 0.01-0.08 at kiosk noise) gives a lamp too rough to
// solve by: it is reported, not used. At 0.07 the vase's rim (0.08 on kiosk draw 0) was left out,
// and its shading with it; since the rims' test reads a rim beside a cast shadow one ring in,
// 0.1 takes it and no scanned mean moves by more than 0.001 (kiosk draws 0 and 1).
constexpr double kLeastAmbient = 0.1;
constexpr double kLeastTilt = 5 * std::numbers::pi / 180;

bool tilted(const LightEstimate& light) {
  return std::acos(std::clamp(light.direction[2], -1.0, 1.0)) >= kLeastTilt;
}

// The light the rim shows is not the paper's: ambient or tilt beyond what is left alone.
bool departs_from_paper(const LightEstimate& light) {
  return light.samples > 0 && (light.ambient >= kLeastAmbient || tilted(light));
}

void take_off_ambient(cv::Mat& shading, const cv::Mat& mask, const LightEstimate& light,
                      double min_shading) {
  if (light.ambient < kLeastAmbient) return;
  const double a = light.ambient;
  for (int y = 0; y < shading.rows; ++y) {
    auto* s = shading.ptr<float>(y);
    const auto* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < shading.cols; ++x) {
      if (m[x] != 0) s[x] = static_cast<float>(std::clamp((s[x] - a) / (1 - a), min_shading, 1.0));
    }
  }
}

// Every f-th pixel, the middle one of each f x f cell: a lower-resolution camera, with no pixel
// mixing the object with the backdrop, so that a rim stays as dark as at full resolution.
template <typename Pixel>
void subsample_into(const cv::Mat& image, int f, cv::Mat& out) {
  for (int y = 0; y < out.rows; ++y) {
    const auto* src = image.ptr<Pixel>(std::min(y * f + f / 2, image.rows - 1));
    auto* dst = out.ptr<Pixel>(y);
    for (int x = 0; x < out.cols; ++x) dst[x] = src[std::min(x * f + f / 2, image.cols - 1)];
  }
}

cv::Mat subsample(const cv::Mat& image, int f) {
  const cv::Size small((image.cols + f - 1) / f, (image.rows + f - 1) / f);
  cv::Mat out(small, image.type());
  // By the pixel's type: a copy of a run-time size is a call to memcpy per pixel.
  switch (image.elemSize()) {
    case 1:
      subsample_into<unsigned char>(image, f, out);
      break;
    case 3:
      subsample_into<cv::Vec3b>(image, f, out);
      break;
    case 4:
      subsample_into<std::uint32_t>(image, f, out);
      break;
    default: {
      const std::size_t bytes = image.elemSize();
      for (int y = 0; y < small.height; ++y) {
        const auto* src = image.ptr<unsigned char>(std::min(y * f + f / 2, image.rows - 1));
        auto* dst = out.ptr<unsigned char>(y);
        for (int x = 0; x < small.width; ++x) {
          const int sx = std::min(x * f + f / 2, image.cols - 1);
          std::copy_n(src + sx * bytes, bytes, dst + x * bytes);
        }
      }
    }
  }
  return out;
}

// Every f-th pixel as subsample takes it, but each the mean of the m x m pixels about it that lie
// on its own side of the outline (`edge`): the pixel of a work frame reduced m times
// (work_frame.hpp), its noise m times lower, without the backdrop a work pixel on the edge mixes
// in (which reads a rim as lit: the clean two-objects at 1920x1080, 0.075 with the middle pixel
// alone, 0.206 with a plain mean, 0.048 so).
cv::Mat subsample_means(const cv::Mat& bgr, int f, int m, const cv::Mat& edge) {
  CV_Assert(bgr.type() == CV_8UC3 && edge.type() == CV_8U && edge.size() == bgr.size());
  const cv::Size small((bgr.cols + f - 1) / f, (bgr.rows + f - 1) / f);
  cv::Mat out(small, CV_8UC3);
  const int before = (m - 1) / 2;
  for (int y = 0; y < small.height; ++y) {
    const int cy = std::min(y * f + f / 2, bgr.rows - 1);
    const int y0 = std::max(0, cy - before), y1 = std::min(bgr.rows, cy - before + m);
    auto* dst = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < small.width; ++x) {
      const int cx = std::min(x * f + f / 2, bgr.cols - 1);
      const int x0 = std::max(0, cx - before), x1 = std::min(bgr.cols, cx - before + m);
      const bool inside = edge.at<unsigned char>(cy, cx) != 0;
      int sum[3] = {0, 0, 0};
      int n = 0;  // at least the middle pixel itself
      for (int yy = y0; yy < y1; ++yy) {
        const auto* src = bgr.ptr<cv::Vec3b>(yy);
        const auto* side = edge.ptr<unsigned char>(yy);
        for (int xx = x0; xx < x1; ++xx) {
          if ((side[xx] != 0) != inside) continue;
          for (int c = 0; c < 3; ++c) sum[c] += src[xx][c];
          ++n;
        }
      }
      for (int c = 0; c < 3; ++c) dst[x][c] = static_cast<unsigned char>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

}  // namespace

ShadingDepth color_sfs(const cv::Mat& full_bgr, const cv::Mat& full_mask, const Params& params,
                       const cv::Mat& light_field, int pixel_mean, const cv::Mat& edge) {
  const int f = params.sfs_downsample;
  const cv::Mat bgr = pixel_mean > 1 ? subsample_means(full_bgr, f, pixel_mean, edge)
                      : f > 1        ? subsample(full_bgr, f)
                                     : full_bgr;
  const cv::Mat mask = f > 1 ? subsample(full_mask, f) : full_mask;
  const bool estimate = params.sfs_light == "estimate";
  ShadingDepth out;
  MaterialOptions options;
  options.max_materials = params.sfs_materials;
  options.tolerance = params.sfs_chroma_tolerance;
  options.samples = params.kmeans_samples;
  options.seed = params.kmeans_seed;
  out.materials = segment_materials(bgr, mask, options);
  cv::Mat value = value_image(bgr);
  cv::Mat field;
  if (estimate && !light_field.empty()) {
    // The backdrop's brightness is the light's fall-off and the lens's vignetting: divided out,
    // a paint reads the same at the frame's corner as at its centre.
    if (light_field.size() == full_bgr.size()) {
      field = f > 1 ? subsample(light_field, f) : light_field;
    } else {
      // Measured on a reduced work frame (work_frame.hpp): a smooth surface, read at the grid's.
      cv::resize(light_field, field, bgr.size(), 0, 0, cv::INTER_LINEAR);
    }
    const double typical = cv::mean(field, mask)[0];
    // The fit is a quadratic: far from the border it may dip towards 0, where no backdrop was.
    if (typical > 1) value = value / (cv::max(field, 0.2 * typical) / typical);
  }
  // The blurred mask serves the albedo's smoothing and the light's outline normals.
  const cv::Mat soft = soft_silhouette(mask);
  // Each object's paints solved apart (split_by_object): the albedo, and the shading read by it.
  const Materials per_object = split_by_object(out.materials, mask);
  const std::vector<double> albedo =
      material_albedo(value, mask, per_object, params.sfs_albedo_percentile, soft, pixel_mean);
  out.albedo = mean_over_objects(albedo, per_object, out.materials.chroma.size());
  out.shading = shading_image(value, mask, per_object, albedo, params.sfs_min_shading);
  // One distance transform serves the fill's, the rims' and the inflation's "how far inside" (it
  // was computed twice, the costliest part of both).
  const cv::Mat inside_by = distance_inside(mask);
  fill_unreadable(out.shading, value, mask, inside_by, per_object, albedo);
  // The lamp the march solves under: the camera's unless a trusted rim fit says otherwise.
  cv::Vec3d lamp(0, 0, 1);
  // The shading corrected for a kiosk's light, a lamp and ambient light both, as the rim showed
  // them (a clean render's rough rims read a tilt that is not there, with no ambient share).
  bool solved_by_light = false;
  if (estimate) {
    // The backdrop beside the object shows the lamp too, in the shadow it throws: what an
    // outline with no rim (a plate's, a box's) cannot say.
    out.light = estimate_light(out.shading, mask, inside_by, soft,
                               read_cast_shadow(bgr, mask, field), pixel_mean <= 1);
    if (out.light.samples > 0 && out.light.residual <= kRoughestLightFit) {
      solved_by_light = out.light.ambient >= kLeastAmbient;
      take_off_ambient(out.shading, mask, out.light, params.sfs_min_shading);
      if (tilted(out.light)) lamp = out.light.direction;
    }
  }
  const bool oblique = lamp[2] < 1;
  const cv::Mat seeds = rim_seeds(out.shading, mask, params.sfs_rim_shading, inside_by, lamp,
                                  oblique ? soft : cv::Mat(), bgr);
  if (params.sfs_smooth > 0) {
    // Near S = 1 the slope sqrt(1/S^2 - 1) is infinitely sensitive to S: noise of 1 % on a flat
    // face reads as slopes of 0.14. S, unlike V, is continuous across paint borders, so it is
    // what is smoothed; the mask-normalised blur keeps the backdrop's S = 1 out of the rim.
    cv::Mat inside, weighted, cover;
    mask.convertTo(inside, CV_32F, 1.0 / 255);
    cv::GaussianBlur(out.shading.mul(inside), weighted, {0, 0}, params.sfs_smooth / f);
    cv::GaussianBlur(inside, cover, {0, 0}, params.sfs_smooth / f);
    cv::Mat smoothed = weighted / cv::max(cover, 1e-6);
    smoothed.copyTo(out.shading, mask);
  }
  cv::Mat speed(out.shading.size(), CV_32F);
  for (int y = 0; y < speed.rows; ++y) {
    const auto* s = out.shading.ptr<float>(y);
    auto* v = speed.ptr<float>(y);
    for (int x = 0; x < speed.cols; ++x) {
      const double c = std::clamp(static_cast<double>(s[x]), params.sfs_min_shading, 1.0);
      v[x] = static_cast<float>(std::sqrt(1.0 / (c * c) - 1.0));
    }
  }
  if (oblique) {
    // The steepest rise where the surface turns edge-on: the camera's march's, S = sfs_min_shading.
    const double ms = params.sfs_min_shading;
    out.depth = fast_marching_oblique(speed, mask, seeds, lamp, f, std::sqrt(1 / (ms * ms) - 1));
  } else {
    out.depth = fast_marching(speed, mask, seeds, f);
  }
  if (params.sfs_prior != "none") {
    // Under a light other than the paper's the solve rests on the lamp's estimate, or on the
    // camera's lamp where a rough rim fit gave none to solve by: the silhouette then weighs more,
    // less so where that light was solved by and the paints are paints, not pieces of the frame's
    // colours (without the ambient share's condition, clean scanned animals, whose rims read a
    // tilt and whose 2-4 paints settle, were taken at three quarters: clean mean 0.1454 ->
    // 0.1462).
    // Measured from the rims, past the straight walls the march was not seeded at: a vase's
    // mouth and foot stand at its full height (kiosk draws 40-119, held out: the vase 0.130 ->
    // 0.113, no other scene's mean moved by more than 0.0003). "piece" stays the `inflation`
    // mode's prior as it is.
    const cv::Mat prior =
        params.sfs_prior == "piece"
            ? inflation(mask, inside_by)
            : silhouette_prior(mask,
                               distance_past_walls(mask, straight_walls(mask, seeds), inside_by));
    out.shading_share =
        fuse_with_inflation(out.depth, mask, prior, f, departs_from_paper(out.light),
                            solved_by_light && out.materials.settled);
  }
  return out;
}

double sample_depth(const cv::Mat& depth, cv::Point p, int downsample) {
  const int f = std::max(1, downsample);
  if (f == 1) return depth.at<float>(p);
  // Grid point j sits on full-resolution pixel f j + f / 2 (see subsample).
  const double gx = static_cast<double>(p.x - f / 2) / f, gy = static_cast<double>(p.y - f / 2) / f;
  const int x0 = std::clamp(static_cast<int>(std::floor(gx)), 0, depth.cols - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(gy)), 0, depth.rows - 1);
  const int x1 = std::min(x0 + 1, depth.cols - 1), y1 = std::min(y0 + 1, depth.rows - 1);
  const double tx = std::clamp(gx - x0, 0.0, 1.0), ty = std::clamp(gy - y0, 0.0, 1.0);
  const double top = (1 - tx) * depth.at<float>(y0, x0) + tx * depth.at<float>(y0, x1);
  const double bottom = (1 - tx) * depth.at<float>(y1, x0) + tx * depth.at<float>(y1, x1);
  return (1 - ty) * top + ty * bottom;
}

unsigned char sample_label(const cv::Mat& label, cv::Point p, int downsample) {
  const int f = std::max(1, downsample);
  const int x = std::clamp(p.x / f, 0, label.cols - 1), y = std::clamp(p.y / f, 0, label.rows - 1);
  return label.at<unsigned char>(y, x);
}

}  // namespace shadescan
