#include "pipeline/params.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "base/error.hpp"
#include "base/hash.hpp"
#include "base/text.hpp"

namespace shadescan {
namespace {

constexpr std::int64_t kLeastWorkPixels = 160 * 120;

[[noreturn]] void bad_value(std::string_view key, std::string_view value, std::string_view want) {
  throw Error(ErrorKind::usage, "parameter '" + std::string(key) + "': '" + std::string(value) +
                                    "' is not " + std::string(want));
}

double parse_number(std::string_view key, std::string_view value, double lo, double hi) {
  double out = 0;
  const auto* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, out);
  if (ec != std::errc() || ptr != end || !std::isfinite(out)) bad_value(key, value, "a number");
  if (out < lo || out > hi) {
    char range[96];
    std::snprintf(range, sizeof range, "in the range %g..%g", lo, hi);
    bad_value(key, value, range);
  }
  return out;
}

std::int64_t parse_integer(std::string_view key, std::string_view value, std::int64_t lo,
                           std::int64_t hi) {
  std::int64_t out = 0;
  const auto* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, out);
  if (ec != std::errc() || ptr != end) bad_value(key, value, "a whole number");
  if (out < lo || out > hi) {
    bad_value(key, value, "in the range " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return out;
}

// The shortest text that reads back as the same double: 0.03, not 0.029999999999999999.
std::string text(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

// One row per key: its help, how to parse it into Params and how to print it back. Keeping all
// three together means a new key cannot be settable but missing from describe() or the hash.
struct Field {
  ParamInfo info;
  std::function<void(Params&, std::string_view)> set;
  std::function<std::string(const Params&)> get;
};

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> f;
    auto real = [&](const char* key, const char* help, double Params::*member, double lo,
                    double hi) {
      f.push_back({{key, help},
                   [=](Params& p, std::string_view v) { p.*member = parse_number(key, v, lo, hi); },
                   [=](const Params& p) { return text(p.*member); }});
    };
    auto integer = [&](const char* key, const char* help, int Params::*member, int lo, int hi) {
      f.push_back({{key, help},
                   [=](Params& p, std::string_view v) {
                     p.*member = static_cast<int>(parse_integer(key, v, lo, hi));
                   },
                   [=](const Params& p) { return std::to_string(p.*member); }});
    };
    auto choice = [&](const char* key, const char* help, std::string Params::*member,
                      std::initializer_list<std::string_view> choices) {
      std::vector<std::string_view> kept(choices);
      f.push_back({{key, help},
                   [=](Params& p, std::string_view v) {
                     for (auto c : kept) {
                       if (c == v) {
                         p.*member = std::string(v);
                         return;
                       }
                     }
                     std::string want = "one of";
                     for (auto c : kept) want += " '" + std::string(c) + "'";
                     bad_value(key, v, want);
                   },
                   [=](const Params& p) { return p.*member; }});
    };
    auto flag = [&](const char* key, const char* help, bool Params::*member) {
      f.push_back({{key, help},
                   [=](Params& p, std::string_view v) {
                     if (v != "true" && v != "false") bad_value(key, v, "true or false");
                     p.*member = v == "true";
                   },
                   [=](const Params& p) { return std::string(p.*member ? "true" : "false"); }});
    };
    // The mode list lives in modes.cpp; mode names are checked there, when the mode is looked up,
    // so that adding a mode does not mean editing this table.
    f.push_back({{"mode", "depth method: paper (default) or another mode --mode lists"},
                 [](Params& p, std::string_view v) {
                   if (v.empty()) bad_value("mode", v, "a mode name");
                   p.mode = std::string(v);
                 },
                 [](const Params& p) { return p.mode; }});
    choice("outline",
           "auto (the mode's) | canny (the paper's edges) | backdrop (what differs from the "
           "backdrop in colour: shadows are not object)",
           &Params::outline, {"auto", "canny", "backdrop"});
    real("canny_low", "Canny lower hysteresis threshold", &Params::canny_low, 0, 10000);
    real("canny_high", "Canny upper hysteresis threshold", &Params::canny_high, 0, 10000);
    integer("dilate_iterations", "3x3 dilations closing gaps in the edges",
            &Params::dilate_iterations, 0, 50);
    f.push_back({{"max_objects",
                  "objects kept, largest first: a number, 0 = all, or auto (1 with the canny "
                  "outline, all with backdrop)"},
                 [](Params& p, std::string_view v) {
                   p.max_objects = v == "auto"
                                       ? Params::auto_objects
                                       : static_cast<int>(parse_integer("max_objects", v, 0, 1000));
                 },
                 [](const Params& p) {
                   return p.max_objects == Params::auto_objects ? std::string("auto")
                                                                : std::to_string(p.max_objects);
                 }});
    real("min_object_area", "backdrop outline: least object, as a fraction of the frame",
         &Params::min_object_area, 0, 1);
    f.push_back({{"background",
                  "backdrop outline: a picture of the empty backdrop (PNG, JPEG, WebP), the "
                  "frame's size; empty = measured from the frame's border"},
                 [](Params& p, std::string_view v) { p.background = std::string(v); },
                 [](const Params& p) { return p.background; }});
    real("dp_epsilon", "Douglas-Peucker tolerance of the outline, px", &Params::dp_epsilon, 0.1,
         100);
    integer("grid_step", "spacing of interior vertices, px", &Params::grid_step, 2, 1000);
    choice("intensity", "auto | value (HSV V) | gray (RGB grey)", &Params::intensity,
           {"auto", "value", "gray"});
    real("depth_scale", "depth of intensity 1.0", &Params::depth_scale, 1e-6, 1e6);
    integer("level_patch",
            "paper: interior vertices read the median of the object pixels within this many px "
            "(0 = their own pixel, the paper's text)",
            &Params::level_patch, 0, 7);
    real("plateau_fringe",
         "paper: neighbours of a plateau (10+ vertices) within this many levels of its mean "
         "join it (0 = off, the paper's text)",
         &Params::plateau_fringe, 0, 100);
    integer("kmeans_k", "colour clusters of the cutting step", &Params::kmeans_k, 2, 16);
    f.push_back({{"kmeans_seed", "seed of the k-means initialisation"},
                 [](Params& p, std::string_view v) {
                   p.kmeans_seed = static_cast<std::uint64_t>(parse_integer(
                       "kmeans_seed", v, 0, std::numeric_limits<std::int64_t>::max()));
                 },
                 [](const Params& p) { return std::to_string(p.kmeans_seed); }});
    integer("kmeans_samples", "object pixels sampled for k-means", &Params::kmeans_samples, 16,
            10'000'000);
    choice("cutting",
           "global: one delta for the whole brightest cluster (the paper); local: one delta per "
           "connected bright region, from its own border edges",
           &Params::cutting, {"global", "local"});
    real("median_radius", "search circle of the median filter, px", &Params::median_radius, 0,
         10000);
    integer("sfs_iterations", "tsai-shah: Jacobi iterations of the Newton step",
            &Params::sfs_iterations, 1, 100000);
    real("sfs_min_shading", "shape from shading: least shading S (caps the slope)",
         &Params::sfs_min_shading, 1e-4, 0.99);
    integer("sfs_downsample", "color-sfs: solve on a grid this many times coarser",
            &Params::sfs_downsample, 1, 16);
    integer("sfs_materials", "color-sfs: most paints told apart by chromaticity",
            &Params::sfs_materials, 1, 16);
    real("sfs_chroma_tolerance", "color-sfs: chromaticity spread within one paint",
         &Params::sfs_chroma_tolerance, 1e-4, 1);
    real("sfs_albedo_percentile", "color-sfs: percentile of a paint's shading taken as 1",
         &Params::sfs_albedo_percentile, 50, 100);
    real("sfs_smooth", "color-sfs: Gaussian sigma on the shading against noise, px (0 = off)",
         &Params::sfs_smooth, 0, 20);
    real("sfs_rim_shading",
         "color-sfs: silhouette pixels with S below this are rims (z = 0), others cliffs",
         &Params::sfs_rim_shading, 0, 1);
    choice("sfs_light",
           "color-sfs: estimate (the backdrop's fall-off divided out, the lamp's direction and "
           "ambient share read from the rim) | camera (a lamp at the camera, no ambient: the "
           "paper's assumption)",
           &Params::sfs_light, {"estimate", "camera"});
    choice(
        "sfs_prior",
        "color-sfs: inflation (the depth fused with the inflated silhouette, the more the two "
        "disagree: the mean of each piece inflated as one round body and of the union of its "
        "inscribed balls, measured from the rims past a straight end with none: a can lying down) "
        "| piece (fused with the first of those alone, to the whole outline, as before "
        "2026-12-25) | none (the shading's depth alone)",
        &Params::sfs_prior, {"inflation", "piece", "none"});
    flag("solid",
         "true: the model is closed into a watertight solid (walls down the outline, a flat "
         "back) for 3D printing; false: the relief alone, an open surface",
         &Params::solid);
    real("base_depth", "solid: the flat back's distance below the lowest vertex, depth units",
         &Params::base_depth, 1e-3, 1e6);
    f.push_back(
        {{"work_pixels",
          "a frame above this many pixels is reduced by a whole factor for the backdrop "
          "outline (its edge then placed on the frame's pixels), and grid_step and "
          "sfs_downsample count the reduced frame's pixels: a number (at least 19200, 160x120), "
          "0 = never, or auto (307200, 640x480, for color-sfs and inflation; 0 for the "
          "others)"},
         [](Params& p, std::string_view v) {
           if (v == "auto") {
             p.work_pixels = Params::auto_work_pixels;
             return;
           }
           const auto n = parse_integer("work_pixels", v, 0, 1'000'000'000);
           // Below 160x120 no outline is worth the name.
           if (n > 0 && n < kLeastWorkPixels)
             bad_value("work_pixels", v, "0, auto or at least 19200 (160x120)");
           p.work_pixels = n;
         },
         [](const Params& p) {
           return p.work_pixels == Params::auto_work_pixels ? std::string("auto")
                                                            : std::to_string(p.work_pixels);
         }});
    f.push_back({{"max_pixels", "largest input accepted, width x height"},
                 [](Params& p, std::string_view v) {
                   p.max_pixels = parse_integer("max_pixels", v, 1, 1'000'000'000);
                 },
                 [](const Params& p) { return std::to_string(p.max_pixels); }});
    return f;
  }();
  return table;
}

}  // namespace

const std::vector<ParamInfo>& param_keys() {
  static const std::vector<ParamInfo> keys = [] {
    std::vector<ParamInfo> k;
    for (const auto& f : fields()) k.push_back(f.info);
    return k;
  }();
  return keys;
}

void set_param(Params& params, std::string_view key, std::string_view value) {
  for (const auto& f : fields()) {
    if (f.info.key == key) {
      f.set(params, value);
      return;
    }
  }
  std::vector<std::string> known;
  for (const auto& f : fields()) known.push_back(f.info.key);
  throw Error(ErrorKind::usage,
              "unknown parameter '" + std::string(key) + "' (known: " + join(known) + ")");
}

std::vector<std::pair<std::string, std::string>> describe(const Params& params) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f : fields()) out.emplace_back(f.info.key, f.get(params));
  return out;
}

std::string params_hash(const Params& params) {
  // Over "key=value\n" lines, so that adding a key changes the digest of every model.
  Fnv1a h;
  for (const auto& [key, value] : describe(params)) h.add(key + "=" + value + "\n");
  return h.hex();
}

}  // namespace shadescan
