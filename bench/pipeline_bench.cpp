// Each stage of the pipeline and the whole reconstruct(), on one core, on the paper's scenes.
// Run: build/bench/shadescan_bench   (numbers go in README.md)
#include <benchmark/benchmark.h>

#include <algorithm>

#include <opencv2/core.hpp>

#include "base/frame_memory.hpp"
#include "io/model.hpp"
#include "pipeline/paper/cutting.hpp"
#include "pipeline/paper/flat_regions.hpp"
#include "pipeline/paper/median_smooth.hpp"
#include "pipeline/paper/vertices.hpp"
#include "pipeline/reconstruct.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

// One scene per size, rendered once: the benchmarks measure the pipeline, not the renderer.
const synth::Scene& scene(int height) {
  static const synth::Scene vga = synth::make_scene("lettered-dome", {640, 480});
  static const synth::Scene hd = synth::make_scene("lettered-dome", {1920, 1080});
  return height == 480 ? vga : hd;
}

}  // namespace

const Reconstruction& reference(int height) {
  static const Reconstruction vga = reconstruct(scene(480).image, Params{});
  static const Reconstruction hd = reconstruct(scene(1080).image, Params{});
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

void BM_Reconstruct(benchmark::State& state) {
  const auto& s = scene(static_cast<int>(state.range(0)));
  Params p;
  p.mode = state.range(1) == 0 ? "paper" : "value";
  for (auto _ : state) benchmark::DoNotOptimize(build_model(reconstruct(s.image, p)));
  state.SetLabel(p.mode);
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
BENCHMARK(BM_Vertices) SIZES;
BENCHMARK(BM_Mesh) SIZES;
BENCHMARK(BM_Intensity) SIZES;
BENCHMARK(BM_FlatRegions) SIZES;
BENCHMARK(BM_Cutting) SIZES;
BENCHMARK(BM_MedianSmooth) SIZES;
BENCHMARK(BM_BuildModel) SIZES;
BENCHMARK(BM_Reconstruct)
    ->Args({480, 0})
    ->Args({480, 1})
    ->Args({1080, 0})
    ->Args({1080, 1})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ComputeStatistics("min", least);

}  // namespace

// Outside the anonymous namespace so that main can warm it up.
const Reconstruction& reference(int height);

}  // namespace shadescan

int main(int argc, char** argv) {
  // The budget is per core: OpenCV's own thread pool would hide the cost of a stage.
  cv::setNumThreads(1);
  shadescan::keep_frame_memory();  // as the daemon does
  // Render and reconstruct the fixtures now, not inside the first timed iteration.
  for (int height : {480, 1080}) shadescan::reference(height);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
