#include "pipeline/sfs/light_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "base/order_statistics.hpp"
#include "pipeline/sfs/soft_silhouette.hpp"

namespace shadescan {
namespace {

struct RimSample {
  double nx = 0, ny = 0;  // the outline's outward normal
  double s = 0;
  double rise = 0;  // S 4 px in less S at the outline: k of S = S0 + k sqrt(d)
};

// At an occluding rim S rises like (1 - ambient) L_z sqrt(2 d / R), R the surface's radius of
// curvature there, which is at most about the object's half-width. An outline that is no rim (a
// low dome meeting the backdrop at a slant, lit alike all round) fits the rim's law as well, as
// ambient light, but its S rises far more slowly: read as a rim, its R comes out many times the
// object's size. Such an outline says nothing of the lamp. Measured, R over the largest distance
// inside: 0.3-1.7 on the rims of every clean scene, up to 2.4 on the kiosk captures but for three
// of 90 (3.9, 4.6, 16); 4.8 on the clean two-colour dome, whose base meets the backdrop at 48 deg.
constexpr double kLargestRimRadius = 4;
// Under a lamp within this of the axis no part of a rim lies in the attached shadow.
constexpr double kLeastRiseTilt = 5 * std::numbers::pi / 180;
// Fewer rim pixels facing the lamp than this and the rise is read over all of them.
constexpr std::size_t kLeastRimSamples = 40;

struct Fit {
  double tilt = 0, azimuth = 0;  // radians
  double ambient = 0;
  double error = 0;  // sum of squared residuals
};

// The unit vector towards a lamp `tilt` off the axis, towards `azimuth` in the image plane.
cv::Vec3d lamp_at(double tilt, double azimuth) {
  return {std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt)};
}

double predicted(const RimSample& r, double lx, double ly) {
  return std::max(0.0, r.nx * lx + r.ny * ly);
}

// The rim as the fits read it, a column per quantity: the grid search below fits ~500 lamps to
// the same samples, and one pass over three plain arrays is what the compiler vectorises.
struct RimColumns {
  std::vector<double> nx, ny, s;
  explicit RimColumns(const std::vector<RimSample>& rim) {
    for (const RimSample& r : rim) {
      nx.push_back(r.nx);
      ny.push_back(r.ny);
      s.push_back(r.s);
    }
  }
};

// For a lamp direction the ambient share has a closed form: S - p = a (1 - p) in least squares.
// With u = S - p and v = 1 - p the residual is u - a v, so one pass summing u u, u v and v v
// gives the share and the error together.
Fit fit_at(const RimColumns& rim, double tilt, double azimuth) {
  const double lx = std::sin(tilt) * std::cos(azimuth), ly = std::sin(tilt) * std::sin(azimuth);
  double uu = 0, uv = 0, vv = 0;
  const std::size_t n = rim.s.size();
  const double* nx = rim.nx.data();
  const double* ny = rim.ny.data();
  const double* s = rim.s.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double p = std::max(0.0, nx[i] * lx + ny[i] * ly);
    const double u = s[i] - p, v = 1 - p;
    uu += u * u;
    uv += u * v;
    vv += v * v;
  }
  const double a = vv > 0 ? std::clamp(uv / vv, 0.0, 0.9) : 0.0;
  return {tilt, azimuth, a, std::max(0.0, uu - 2 * a * uv + a * a * vv)};
}

Fit search(const RimColumns& rim, double tilt_lo, double tilt_hi, double tilt_step, double az_lo,
           double az_hi, double az_step) {
  Fit best = fit_at(rim, 0, 0);
  for (double t = std::max(0.0, tilt_lo); t <= tilt_hi + 1e-9; t += tilt_step) {
    for (double a = az_lo; a < az_hi - 1e-9; a += az_step) {
      const Fit f = fit_at(rim, t, a);
      if (f.error < best.error) best = f;
    }
  }
  return best;
}

Fit search_all(const std::vector<RimSample>& samples) {
  constexpr double deg = std::numbers::pi / 180;
  const RimColumns rim(samples);
  const Fit coarse = search(rim, 0, 50 * deg, 5 * deg, 0, 360 * deg, 10 * deg);
  return search(rim, coarse.tilt - 5 * deg, coarse.tilt + 5 * deg, 1 * deg,
                coarse.azimuth - 10 * deg, coarse.azimuth + 10 * deg, 2 * deg);
}

struct CliffSample {
  double nx = 0, ny = 0;  // the outline's outward normal
  double s = 0;           // S 2 px inside
  double face = 0;        // S kFaceProbe px inside (s where the object is thinner)
};

constexpr double kLeastSwing = 0.05;  // of S; the dome swings by 0.13-0.21
constexpr double kLeastSpread = 0.3;  // of 0.5 round a closed outline
constexpr double kLargestCliffTilt = 30 * std::numbers::pi / 180;  // beyond a kiosk's lamp

// An outline that is no rim: the object meets the backdrop at one slant sigma all round (a dome,
// a cap). Its normal there is (sin sigma n_out, cos sigma), so round the outline, under the
// paper's light (no ambient share),
//   S = cos sigma cos t + sin sigma sin t cos(theta - azimuth),
// a sinusoid in the outline's direction theta whose phase is the lamp's azimuth. Fitted as S = A
// + c n_x + d n_y by least squares, it gives the azimuth, and with B = |(c, d)| the tilt: A^2 /
// cos^2 t + B^2 / sin^2 t = 1 is a quadratic in cos^2 t. Its two roots swap sigma and t: the
// smaller angle is taken for the lamp's (a kiosk's lamp is within 25 deg of the axis, a dome's
// foot steeper). Measured on the two-colour dome (kiosk draws 0-5): azimuth within 2 deg of the
// lamp's, tilt 11-17 deg against 17-22 (the ambient share, left out, flattens the sinusoid).
// A swing below kLeastSwing is left alone: a plate's edge (the sphere-on-plate) swings by
// 0.03, which the plate's flat face does not explain; read as a lamp it was 13-34 deg off in
// azimuth, and on kiosk draw 6 the march under it made the scene worse (0.098 -> 0.186).
// An outline that faces one way more than others (a part cut by the frame's edge) says nothing.
LightEstimate cliff_lamp(const std::vector<CliffSample>& outline) {
  LightEstimate none;
  if (outline.size() < 100) return none;
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d atb(0, 0, 0);
  for (const CliffSample& c : outline) {
    const cv::Vec3d r(1, c.nx, c.ny);
    ata += r * r.t();
    atb += r * c.s;
  }
  const double n = static_cast<double>(outline.size());
  // Round a closed outline the normal's directions have covariance I / 2.
  const cv::Matx22d spread(ata(1, 1) / n, ata(1, 2) / n, ata(2, 1) / n, ata(2, 2) / n);
  cv::Vec2d eig;
  cv::eigen(spread, eig);
  cv::Vec3d abc;
  if (std::min(eig[0], eig[1]) < kLeastSpread || !cv::solve(ata, atb, abc, cv::DECOMP_CHOLESKY))
    return none;
  double sq = 0;
  for (const CliffSample& c : outline) {
    const double e = c.s - (abc[0] + abc[1] * c.nx + abc[2] * c.ny);
    sq += e * e;
  }
  const double A = abc[0], B = std::hypot(abc[1], abc[2]);
  // A swing round the outline within its noise has no azimuth (a plate under the camera's lamp).
  const double residual = std::sqrt(sq / n);
  if (B < std::max(kLeastSwing, 3 * residual * std::sqrt(2 / n))) return none;
  const double sum = 1 + A * A - B * B, disc = sum * sum - 4 * A * A;
  if (A <= 0 || disc < 0) return none;
  const double tilt = std::acos(std::sqrt(std::clamp(0.5 * (sum + std::sqrt(disc)), 0.0, 1.0)));
  if (tilt > kLargestCliffTilt) return none;
  const double azimuth = std::atan2(abc[2], abc[1]);
  LightEstimate out;
  out.direction = lamp_at(tilt, azimuth);
  out.samples = static_cast<int>(outline.size());
  out.residual = residual;
  return out;
}

// The cast shadow (cast_shadow.hpp) gives what the outline alone cannot: the lamp's azimuth phi,
// and a second equation for the ambient share, r = a / (a + (1 - a) cos t). Round the outline at
// phi the cliff's law reads
//   S = A + C cos(theta - phi),  A = a + (1 - a) cos sigma cos t,  C = (1 - a) sin sigma sin t.
// A face facing the camera all round (sigma = 0: a plate, a box's lid, a coin) swings by less
// than kLeastSwing; there the face's level F = a + (1 - a) cos t, which with r gives
//   cos t = F (1 - r) / (1 - F r),  a = r F
// (the face's S over the lit backdrop's, both facing the camera). F is read kFaceProbe px in:
// the face's first pixels mix with the shadow beside it, and the plate of kiosk draw 0 read from
// 2 px in came out 3 deg steeper than the lamp's 24, from 5 px in within 0.5 deg. An outline that
// swings more meets the backdrop at a slant: with a tied to t by r, the smallest tilt that
// explains A and C is the lamp's, as cliff_lamp takes it; none within a kiosk's reach leaves it
// to cliff_lamp.
LightEstimate shadow_cliff_lamp(const std::vector<CliffSample>& outline, const CastShadow& shadow) {
  if (outline.size() < 100) return {};
  const double cx = std::cos(shadow.azimuth), cy = std::sin(shadow.azimuth);
  cv::Matx22d ata = cv::Matx22d::zeros();
  cv::Vec2d atb(0, 0);
  for (const CliffSample& c : outline) {
    const cv::Vec2d row(1, c.nx * cx + c.ny * cy);
    ata += row * row.t();
    atb += row * c.s;
  }
  cv::Vec2d fit;
  if (!cv::solve(ata, atb, fit, cv::DECOMP_CHOLESKY)) return cliff_lamp(outline);
  double sq = 0;
  for (const CliffSample& c : outline) {
    const double e = c.s - (fit[0] + fit[1] * (c.nx * cx + c.ny * cy));
    sq += e * e;
  }
  const double A = fit[0], C = fit[1], r = shadow.ratio;
  if (A <= 0 || A >= 1 || r <= 0 || r >= 1) return cliff_lamp(outline);
  auto ambient_at = [r](double c) { return r * c / (1 - r + r * c); };
  double tilt = -1;
  if (C < kLeastSwing) {
    std::vector<double> face;
    for (const CliffSample& c : outline) face.push_back(c.face);
    const double F = median_in_place(face);
    tilt = std::acos(std::clamp(F * (1 - r) / (1 - F * r), 0.0, 1.0));
  } else {
    // (cos sigma)^2 + (sin sigma)^2 - 1 as a function of t; its first root from the axis.
    auto excess = [&](double t) {
      const double a = ambient_at(std::cos(t));
      const double cs = (A - a) / ((1 - a) * std::cos(t)), ss = C / ((1 - a) * std::sin(t));
      return cs * cs + ss * ss - 1;
    };
    constexpr double step = 0.25 * std::numbers::pi / 180;
    double before = excess(step);
    for (double t = 2 * step; t <= kLargestCliffTilt + 1e-9; t += step) {
      const double now = excess(t);
      if ((before > 0) != (now > 0)) {
        tilt = t - step * now / (now - before);
        break;
      }
      before = now;
    }
  }
  if (tilt < 0 || tilt > kLargestCliffTilt) return cliff_lamp(outline);
  LightEstimate out;
  out.direction = {std::sin(tilt) * cx, std::sin(tilt) * cy, std::cos(tilt)};
  out.ambient = std::clamp(ambient_at(std::cos(tilt)), 0.0, 0.9);
  out.samples = static_cast<int>(outline.size());
  out.residual = std::sqrt(sq / static_cast<double>(outline.size()));
  return out;
}

// A shadow on one side of the object, not a dark ring all round it.
constexpr double kLeastConcentration = 0.3;
// A rim fit whose ambient share is far above what the shadow shows is no rim: lit by the ambient
// light alone a shadow reads at least a of the lit backdrop (a / (a + (1 - a) cos t) >= a), less
// where the object's foot hides some of the ambient. On kiosk draws 0-3 every rim fit beside a
// shadow is below the shadow's ratio or within 0.05 above it; the edge of the sphere-on-plate's
// plate, a cliff read as a rim on draw 1, fitted 0.68 beside a shadow of 0.20.
constexpr double kAmbientSlack = 0.15;
// Nor is a rim fit steeper than a kiosk's lamp (kLargestCliffTilt) beside a shadow: the same
// plate's edge fitted 37-55 deg on kiosk draws 2, 3, 8 and 9 (its NRMSE 0.139-0.147), which the
// shadow's reading puts at 1-7 deg off the lamp (0.100-0.116). Of the scanned shapes' rims, the
// few fitted steeper (camels, cows, an elephant, a dragon: 31-33 deg against lamps of 18-24)
// move by 0.006 at most.

}  // namespace

LightEstimate estimate_light(const cv::Mat& shading, const cv::Mat& mask, const cv::Mat& inside_by,
                             const cv::Mat& soft_given, const CastShadow& shadow,
                             bool first_pixel_blurred) {
  const bool shadow_seen = shadow.pixels > 0 && shadow.concentration >= kLeastConcentration;
  auto outline_lamp = [&](const std::vector<CliffSample>& outline) {
    return shadow_seen ? shadow_cliff_lamp(outline, shadow) : cliff_lamp(outline);
  };
  // The outward normal of the outline, from the gradient of the blurred mask.
  const cv::Mat soft = soft_given.empty() ? soft_silhouette(mask) : soft_given;
  cv::Mat gx, gy;
  cv::Sobel(soft, gx, CV_32F, 1, 0);
  cv::Sobel(soft, gy, CV_32F, 0, 1);
  std::vector<RimSample> rim;
  std::vector<CliffSample> outline;
  std::size_t border = 0, cliffs = 0, blurred = 0;
  constexpr int kEdge = 3;  // an object cut by the frame's edge has no rim there
  constexpr double kProbe = 3;
  constexpr double kCliffRise = 0.02, kCliffShading = 0.5;
  constexpr double kCliffProbe = 2;
  // A face's level is read further in, clear of its edge, where the pixels mix with what lies
  // beside them (a lens's blur, a penumbra; see shadow_cliff_lamp).
  constexpr double kFaceProbe = 5;
  for (int y = kEdge; y < mask.rows - kEdge; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* d = inside_by.ptr<float>(y);
    const auto* s = shading.ptr<float>(y);
    const auto* dx = gx.ptr<float>(y);
    const auto* dy = gy.ptr<float>(y);
    for (int x = kEdge; x < mask.cols - kEdge; ++x) {
      if (m[x] == 0 || d[x] > 1.5f) continue;
      const double len = std::hypot(dx[x], dy[x]);
      if (len < 1e-3) continue;
      const double nx = -dx[x] / len, ny = -dy[x] / len;
      // Towards an occluding rim the surface turns like sqrt(distance): S read 1 and 4 px in is
      // carried to the outline itself (2 S1 - S4), where the normal lies in the image plane.
      // Without it the normal's slant at the first pixel reads as ambient light.
      const int ix = static_cast<int>(std::lround(x - kProbe * nx)),
                iy = static_cast<int>(std::lround(y - kProbe * ny));
      if (ix < 0 || iy < 0 || ix >= mask.cols || iy >= mask.rows) continue;
      if (mask.at<unsigned char>(iy, ix) == 0) continue;
      const double s1 = s[x], s4 = shading.at<float>(iy, ix);
      // Lit like a face from kCliffProbe to kFaceProbe px in, clear of the outline's first pixel.
      bool face_inside = false;
      {
        const int jx = static_cast<int>(std::lround(x - kCliffProbe * nx)),
                  jy = static_cast<int>(std::lround(y - kCliffProbe * ny));
        if (mask.at<unsigned char>(jy, jx) != 0) {
          const double at_edge = shading.at<float>(jy, jx);
          const int fx = static_cast<int>(std::lround(x - kFaceProbe * nx)),
                    fy = static_cast<int>(std::lround(y - kFaceProbe * ny));
          const bool deep = fx >= 0 && fy >= 0 && fx < mask.cols && fy < mask.rows &&
                            mask.at<unsigned char>(fy, fx) != 0;
          const double face = deep ? shading.at<float>(fy, fx) : at_edge;
          outline.push_back({nx, ny, at_edge, face});
          face_inside =
              first_pixel_blurred && deep && face - at_edge < kCliffRise && at_edge > kCliffShading;
        }
      }
      // A cliff: lit like a face up to its edge, where a rim would be darker than inside.
      ++border;
      if (s4 - s1 < kCliffRise && s1 > kCliffShading) {
        ++cliffs;
        continue;
      }
      // Through a kiosk's lens and JPEG a cliff's first pixel mixes with the paper beside it and
      // reads darker: its rise passes for a rim's, and the face's S, fitted as a rim's, pulls the
      // lamp its way (the vase's mouth and foot, on the four tuning draws whose lamp the fit put
      // 10-22 deg off: l_y 0.16-0.37 off towards the mouth). Lit like a face clear of that
      // pixel, it is a cliff too. On a reduced frame's grid (at 1920x1080 a grid pixel is six
      // of the frame's) the blur stays within the first pixel, and read so the vase lost
      // instead (kiosk draws 0-7: 0.074 -> 0.081).
      if (face_inside) {
        ++blurred;
        continue;
      }
      rim.push_back({nx, ny, std::clamp(2 * s1 - s4, 0.0, 1.0), s4 - s1});
    }
  }
  LightEstimate out;
  // Too little outline to say anything of the lamp.
  if (rim.size() < 40) return outline_lamp(outline);
  if (3 * (cliffs + blurred) > border) {
    // Mostly cliffs, more than the trimmed fit below can leave out (a third): the outline's lamp.
    // Where the cliffs read clear of their blurred first pixel are what makes it so (a vase's
    // mouth and foot), only if that lamp fits: the vase of kiosk draw 10, solved under the
    // camera's lamp after the outline's fitted too roughly to take, went 0.067 -> 0.177, and
    // under its rims' lamp it stays 0.066.
    LightEstimate by_outline = outline_lamp(outline);
    if (3 * cliffs > border || (by_outline.samples > 0 && by_outline.residual <= kRoughestLightFit))
      return by_outline;
  }
  // A thousand rim pixels are as good as all of them for three numbers, and cost a millisecond.
  if (rim.size() > 1500) {
    std::vector<RimSample> few;
    const double step = static_cast<double>(rim.size()) / 1500;
    for (double i = 0; i < static_cast<double>(rim.size()); i += step)
      few.push_back(rim[static_cast<std::size_t>(i)]);
    rim = std::move(few);
  }
  Fit fit = search_all(rim);
  // Cliffs and pixels where the object meets another read the face's shading, not the rim's:
  // the worst third of the residuals is left out and the lamp fitted again.
  {
    const cv::Vec3d lamp = lamp_at(fit.tilt, fit.azimuth);
    const double lx = lamp[0], ly = lamp[1];
    std::vector<std::pair<double, std::size_t>> residual;
    for (std::size_t i = 0; i < rim.size(); ++i) {
      const double e = rim[i].s - (fit.ambient + (1 - fit.ambient) * predicted(rim[i], lx, ly));
      residual.emplace_back(std::abs(e), i);
    }
    std::sort(residual.begin(), residual.end());
    std::vector<RimSample> kept;
    for (std::size_t i = 0; i < residual.size() * 2 / 3; ++i)
      kept.push_back(rim[residual[i].second]);
    rim = std::move(kept);
  }
  fit = search_all(rim);
  if (shadow_seen && (fit.ambient > shadow.ratio + kAmbientSlack || fit.tilt > kLargestCliffTilt))
    return outline_lamp(outline);
  {
    // Where the rim turns away from a lamp off the axis its first pixels lie in the attached
    // shadow and read the ambient share alone: S rises only beyond the terminator, and their
    // rise of nearly 0 says nothing of R. They are left out of the median: the vase lit from
    // its side (kiosk draws 10 and 21, half its rim turned away) read R at 4.6 and 7.8 times
    // the largest distance inside, over kLargestRimRadius, and left a lamp 4 deg off the truth
    // unused; without them 1.4 and 3.0 (draws 0 and 3, lit from above: 1.1 / 1.5 -> 1.0 / 1.1).
    const cv::Vec3d lamp = lamp_at(fit.tilt, fit.azimuth);
    const double lx = lamp[0], ly = lamp[1];
    std::vector<double> rises;
    for (const RimSample& r : rim)
      if (fit.tilt < kLeastRiseTilt || predicted(r, lx, ly) > 0) rises.push_back(r.rise);
    if (rises.size() < kLeastRimSamples) {
      rises.clear();
      for (const RimSample& r : rim) rises.push_back(r.rise);
    }
    const double k = median_in_place(rises);
    double deepest = 0;
    cv::minMaxLoc(inside_by, nullptr, &deepest, nullptr, nullptr, mask);
    const double lit = (1 - fit.ambient) * std::cos(fit.tilt);
    if (k <= 0 || 2 * (lit / k) * (lit / k) > kLargestRimRadius * deepest)
      return outline_lamp(outline);
  }
  out.direction = lamp_at(fit.tilt, fit.azimuth);
  out.ambient = fit.ambient;
  out.samples = static_cast<int>(rim.size());
  out.residual = std::sqrt(fit.error / static_cast<double>(rim.size()));
  return out;
}

}  // namespace shadescan
