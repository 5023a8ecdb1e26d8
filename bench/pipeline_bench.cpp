// Each stage of the pipeline and the whole reconstruct(), on one core, on the paper's scenes; and
// what the daemon adds per frame for the spool's "png" preview and "glb".
// Run: build/bench/shadescan_bench   (numbers go in README.md)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "base/frame_memory.hpp"
#include "io/glb_file.hpp"
#include "io/model.hpp"
#include "io/png_file.hpp"
#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/paper/cutting.hpp"
#include "pipeline/paper/flat_regions.hpp"
#include "pipeline/paper/median_smooth.hpp"
#include "pipeline/paper/vertices.hpp"
#include "pipeline/pixel_values.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/sfs/albedo.hpp"
#include "pipeline/sfs/cast_shadow.hpp"
#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/eikonal.hpp"
#include "pipeline/sfs/inflation.hpp"
#include "pipeline/sfs/materials.hpp"
#include "pipeline/sfs/walls.hpp"
#include "render/render.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

// One scene per size, rendered once: the benchmarks measure the pipeline, not the renderer.
const synth::Scene& scene(int height) {
  static const synth::Scene vga = synth::make_scene("lettered-dome", {640, 480});
  static const synth::Scene hd = synth::make_scene("lettered-dome", {1920, 1080});
  return height == 480 ? vga : hd;
}

// The same scene as a kiosk camera delivers it (paper backdrop, lamp off the axis, cast shadow,
// noise, JPEG), rendered once.
const synth::Scene& kiosk_scene(int height) {
  static const synth::Scene vga =
      synth::kiosk_capture(scene(480), synth::kiosk_for("lettered-dome"));
  static const synth::Scene hd =
      synth::kiosk_capture(scene(1080), synth::kiosk_for("lettered-dome"));
  return height == 480 ? vga : hd;
}

}  // namespace

const Reconstruction& reference(int height) {
  static const Reconstruction vga = reconstruct(scene(480).image, Params{});
  static const Reconstruction hd = reconstruct(scene(1080).image, Params{});
  return height == 480 ? vga : hd;
}

const Model& reference_model(int height) {
  static const Model vga = build_model(reference(480));
  static const Model hd = build_model(reference(1080));
  return height == 480 ? vga : hd;
}

namespace {

Params value_params() {
  Params p;
  p.intensity = "value";
  return p;
}

void BM_Contour(benchmark::State& state) {
  const auto& s = scene(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(find_outline(s.image, Params{}));
}

// The backdrop outline on the kiosk camera's picture of the scene (border fit, classification,
// clean-up, components, the edge at half coverage).
void BM_BackdropContour(benchmark::State& state) {
  const cv::Mat& image = kiosk_scene(static_cast<int>(state.range(0))).image;
  Params p;
  p.outline = "backdrop";
  p.max_objects = 0;
  for (auto _ : state) {
    const BackdropModel model = backdrop_from_border(image);
    benchmark::DoNotOptimize(backdrop_outline(image, model, p));
  }
}

void BM_Vertices(benchmark::State& state) {
  const auto& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(generate_vertices(r.outline, Params{}));
}

void BM_Mesh(benchmark::State& state) {
  const auto& r = reference(static_cast<int>(state.range(0)));
  const VertexSet v = generate_vertices(r.outline, Params{});
  for (auto _ : state) benchmark::DoNotOptimize(triangulate(v));
  state.counters["vertices"] = static_cast<double>(v.points.size());
}

void BM_Intensity(benchmark::State& state) {
  const auto& s = scene(static_cast<int>(state.range(0)));
  const auto& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto pixels = sample_pixels(r.outline.mask, r.mesh.points);
    benchmark::DoNotOptimize(sample_levels(s.image, pixels, IntensityKind::value, 100));
    benchmark::DoNotOptimize(sample_colors(s.image, pixels));
  }
}

void BM_FlatRegions(benchmark::State& state) {
  const auto& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(flat_regions(r.mesh, r.level));
}

void BM_Cutting(benchmark::State& state) {
  const auto& s = scene(static_cast<int>(state.range(0)));
  const auto& r = reference(static_cast<int>(state.range(0)));
  const Params p = value_params();
  for (auto _ : state) {
    const Clusters c = cluster_colors(s.image, r.outline.mask, r.color, p, IntensityKind::value);
    benchmark::DoNotOptimize(cutting_delta(r.mesh.edges, r.level, c.label, c.brightest()));
  }
}

void BM_MedianSmooth(benchmark::State& state) {
  const auto& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(median_smooth(r.mesh.points, r.level, 15));
}

void BM_BuildModel(benchmark::State& state) {
  const auto& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(build_model(r));
}

// The spool's "png" preview at its default size (output.preview_size, 480x360): the render's
// three-quarter view, then the PNG encoding, each timed alone and together as Spool::stage
// runs them (the write and fsync are the disk's, not timed here), of the models above.
void BM_PreviewRender(benchmark::State& state) {
  const Model& m = reference_model(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(render::render_model(m, render::View::iso, {480, 360}));
}

void BM_PreviewPng(benchmark::State& state) {
  const cv::Mat picture = render::render_model(reference_model(static_cast<int>(state.range(0))),
                                               render::View::iso, {480, 360});
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(picture, PngEffort::fast));
}

void BM_Preview(benchmark::State& state) {
  const Model& m = reference_model(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        encode_png(render::render_model(m, render::View::iso, {480, 360}), PngEffort::fast));
}

// The spool's "glb": the model serialised by tinygltf into memory.
void BM_Glb(benchmark::State& state) {
  const Model& m = reference_model(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(glb_bytes(m, "bench"));
}

// color-sfs works on every sfs_downsample-th pixel: its parts are timed on that grid, taken here
// as color_sfs() takes it (the middle pixel of each cell), outside the timed loop.
cv::Mat every_nth(const cv::Mat& image, int f) {
  const cv::Size small((image.cols + f - 1) / f, (image.rows + f - 1) / f);
  cv::Mat out(small, image.type());
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      const cv::Point from(std::min(x * f + f / 2, image.cols - 1),
                           std::min(y * f + f / 2, image.rows - 1));
      image(cv::Rect(from, cv::Size(1, 1))).copyTo(out(cv::Rect(x, y, 1, 1)));
    }
  }
  return out;
}

struct SfsGrid {
  cv::Mat bgr, mask, value;
  ShadingDepth solved;  // the whole solve once, for the inputs of the later parts
  cv::Mat seeds, speed;
};

const SfsGrid& sfs_grid(int height) {
  auto make = [](int h) {
    const Params p;
    SfsGrid g;
    g.bgr = every_nth(scene(h).image, p.sfs_downsample);
    g.mask = every_nth(reference(h).outline.mask, p.sfs_downsample);
    g.value = value_image(g.bgr);
    g.solved = color_sfs(scene(h).image, reference(h).outline.mask, p);
    g.seeds = rim_seeds(g.solved.shading, g.mask, p.sfs_rim_shading);
    g.speed = cv::Mat(g.solved.shading.size(), CV_32F);
    for (int y = 0; y < g.speed.rows; ++y) {
      for (int x = 0; x < g.speed.cols; ++x) {
        const double c = std::max(static_cast<double>(g.solved.shading.at<float>(y, x)), 0.02);
        g.speed.at<float>(y, x) = static_cast<float>(std::sqrt(1.0 / (c * c) - 1.0));
      }
    }
    return g;
  };
  static const SfsGrid vga = make(480);
  static const SfsGrid hd = make(1080);
  return height == 480 ? vga : hd;
}

void BM_SfsMaterials(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  const Params p;
  MaterialOptions o;
  o.max_materials = p.sfs_materials;
  o.tolerance = p.sfs_chroma_tolerance;
  o.samples = p.kmeans_samples;
  o.seed = p.kmeans_seed;
  for (auto _ : state) benchmark::DoNotOptimize(segment_materials(g.bgr, g.mask, o));
  state.counters["materials"] = static_cast<double>(g.solved.albedo.size());
}

void BM_SfsAlbedo(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(material_albedo(g.value, g.mask, g.solved.materials, 99));
  }
}

void BM_SfsRimSeeds(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(rim_seeds(g.solved.shading, g.mask, 0.5));
}

void BM_FastMarching(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  const double f = Params{}.sfs_downsample;
  for (auto _ : state) benchmark::DoNotOptimize(fast_marching(g.speed, g.mask, g.seeds, f));
  state.counters["pixels"] = cv::countNonZero(g.mask);
}

// The same grid marched under a lamp 20 deg off the axis (color-sfs's march when the rim shows
// such a lamp): the quadratic of the oblique light at every two-axis update.
void BM_FastMarchingOblique(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  const double f = Params{}.sfs_downsample;
  const double t = 20 * 3.14159265358979323846 / 180;
  const cv::Vec3d lamp(std::sin(t) * std::cos(1.0), std::sin(t) * std::sin(1.0), std::cos(t));
  for (auto _ : state)
    benchmark::DoNotOptimize(fast_marching_oblique(g.speed, g.mask, g.seeds, lamp, f, 50));
  state.counters["pixels"] = cv::countNonZero(g.mask);
}

// The silhouette prior the march's depth is fused with, on the solve's grid: the piece's
// inflation and the union of its inscribed balls (two envelopes of parabolas over the grid).
void BM_SilhouettePrior(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  const cv::Mat inside = distance_inside(g.mask);
  for (auto _ : state) benchmark::DoNotOptimize(silhouette_prior(g.mask, inside));
}

// The walls' search on the solve's grid (the dome's outline is all rim: none found), and the
// distance past walls where there are some (its left tenth of border pixels taken for one).
void BM_StraightWalls(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(straight_walls(g.mask, g.seeds));
}

void BM_DistancePastWalls(benchmark::State& state) {
  const auto& g = sfs_grid(static_cast<int>(state.range(0)));
  const cv::Mat inside = distance_inside(g.mask);
  cv::Mat inner;
  cv::erode(g.mask, inner, cv::Mat());
  cv::Mat walls = g.mask & ~inner;
  const cv::Rect box = cv::boundingRect(g.mask);
  walls.colRange(box.x + box.width / 10, walls.cols).setTo(0);
  for (auto _ : state) benchmark::DoNotOptimize(distance_past_walls(g.mask, walls, inside));
  state.counters["walls"] = cv::countNonZero(walls);
}

// The whole color-sfs stage (grid, paints, albedo, shading and its fill, rims, fast marching).
void BM_ColorSfs(benchmark::State& state) {
  const auto& s = scene(static_cast<int>(state.range(0)));
  const auto& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(color_sfs(s.image, r.outline.mask, Params{}));
}

const char* const kModes[] = {"paper", "value", "color-sfs"};

void BM_Reconstruct(benchmark::State& state) {
  const auto& s = scene(static_cast<int>(state.range(0)));
  Params p;
  p.mode = kModes[state.range(1)];
  for (auto _ : state) benchmark::DoNotOptimize(build_model(reconstruct(s.image, p)));
  state.SetLabel(p.mode);
}

// The daemon's shipped mode on what a kiosk camera delivers (the same dome, paper backdrop, lamp
// off the axis, noise, JPEG): on such a frame the paints' search runs every k up to the most,
// which the clean dome above never does.
void BM_ReconstructKiosk(benchmark::State& state) {
  const cv::Mat& image = kiosk_scene(static_cast<int>(state.range(0))).image;
  Params p;
  p.mode = "color-sfs";
  for (auto _ : state) benchmark::DoNotOptimize(build_model(reconstruct(image, p)));
  state.SetLabel(p.mode);
}

// The same frame worked on at its own size (work_pixels = 0): what the work frame saves at 1080p
// (pipeline/work_frame.hpp; at 640x480 the two are the same run).
void BM_ReconstructKioskFullSize(benchmark::State& state) {
  const cv::Mat& image = kiosk_scene(static_cast<int>(state.range(0))).image;
  Params p;
  p.mode = "color-sfs";
  p.work_pixels = 0;
  for (auto _ : state) benchmark::DoNotOptimize(build_model(reconstruct(image, p)));
  state.SetLabel(p.mode);
}

// The paints alone on that frame, at half its resolution (a pixel of each 2 x 2, as the solve's
// grid takes it).
void BM_SfsMaterialsKiosk(benchmark::State& state) {
  const synth::Scene& kiosk = kiosk_scene(static_cast<int>(state.range(0)));
  cv::Mat grid, mask;
  cv::resize(kiosk.image, grid, {}, 0.5, 0.5, cv::INTER_NEAREST);
  cv::resize(kiosk.mask, mask, {}, 0.5, 0.5, cv::INTER_NEAREST);
  std::size_t found = 0;
  for (auto _ : state) found = segment_materials(grid, mask, MaterialOptions{}).chroma.size();
  state.counters["materials"] = static_cast<double>(found);
}

// The cast shadow's reading on that frame, on the solve's grid (a pixel of each 2 x 2 at 640x480;
// at 1920x1080 of each 6 x 6, the work frame's 2 x 2).
void BM_CastShadowKiosk(benchmark::State& state) {
  const int height = static_cast<int>(state.range(0));
  const synth::Scene& kiosk = kiosk_scene(height);
  Params p;
  p.mode = "color-sfs";
  const Reconstruction r = reconstruct(kiosk.image, p);
  const double f = height == 480 ? 0.5 : 1.0 / 6;
  cv::Mat grid, mask, field;
  cv::resize(kiosk.image, grid, {}, f, f, cv::INTER_NEAREST);
  cv::resize(r.outline.mask, mask, grid.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(r.backdrop_light, field, grid.size(), 0, 0, cv::INTER_LINEAR);
  int pixels = 0;
  for (auto _ : state) pixels = read_cast_shadow(grid, mask, field).pixels;
  state.counters["shadow_px"] = pixels;
}

// The least time of the repetitions is the cost of the code itself; the mean also holds whatever
// else the machine was doing (a build on the other core, a CI neighbour).
double least(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

#define SIZES                         \
  ->Arg(480)                          \
      ->Arg(1080)                     \
      ->Unit(benchmark::kMillisecond) \
      ->Repetitions(5)                \
      ->ComputeStatistics("min", least)
BENCHMARK(BM_Contour) SIZES;
BENCHMARK(BM_BackdropContour) SIZES;
BENCHMARK(BM_Vertices) SIZES;
BENCHMARK(BM_Mesh) SIZES;
BENCHMARK(BM_Intensity) SIZES;
BENCHMARK(BM_FlatRegions) SIZES;
BENCHMARK(BM_Cutting) SIZES;
BENCHMARK(BM_MedianSmooth) SIZES;
BENCHMARK(BM_BuildModel) SIZES;
BENCHMARK(BM_PreviewRender) SIZES;
BENCHMARK(BM_PreviewPng) SIZES;
BENCHMARK(BM_Preview) SIZES;
BENCHMARK(BM_Glb) SIZES;
BENCHMARK(BM_SfsMaterials) SIZES;
BENCHMARK(BM_SfsAlbedo) SIZES;
BENCHMARK(BM_SfsRimSeeds) SIZES;
BENCHMARK(BM_FastMarching) SIZES;
BENCHMARK(BM_FastMarchingOblique) SIZES;
BENCHMARK(BM_SilhouettePrior) SIZES;
BENCHMARK(BM_StraightWalls) SIZES;
BENCHMARK(BM_DistancePastWalls) SIZES;
BENCHMARK(BM_ColorSfs) SIZES;
BENCHMARK(BM_Reconstruct)
    ->ArgsProduct({{480, 1080}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ComputeStatistics("min", least);
BENCHMARK(BM_SfsMaterialsKiosk) SIZES;
BENCHMARK(BM_CastShadowKiosk) SIZES;
BENCHMARK(BM_ReconstructKiosk) SIZES;
BENCHMARK(BM_ReconstructKioskFullSize)
    ->Arg(1080)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ComputeStatistics("min", least);

}  // namespace

// Outside the anonymous namespace so that main can warm them up.
const Reconstruction& reference(int height);
const Model& reference_model(int height);

}  // namespace shadescan

int main(int argc, char** argv) {
  // The budget is per core: OpenCV's own thread pool would hide the cost of a stage.
  cv::setNumThreads(1);
  shadescan::keep_frame_memory();  // as the daemon does
  // Render and reconstruct the fixtures now, not inside the first timed iteration.
  for (int height : {480, 1080}) shadescan::reference(height);
  for (int height : {480, 1080}) shadescan::reference_model(height);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
