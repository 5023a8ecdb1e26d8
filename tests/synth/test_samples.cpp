// The committed samples/ are what the generator makes today (scripts/make-samples): a change to
// a scene without regenerating them fails here, not in the demo.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "synth/scene.hpp"
#include "synth/scene_files.hpp"

namespace shadescan::synth {
namespace {

namespace fs = std::filesystem;

fs::path samples_dir() {
  const char* dir = std::getenv("SHADESCAN_SOURCE_DIR");
  return fs::path(dir ? dir : ".") / "samples";
}

cv::Mat read(const fs::path& path) {
  cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(m.empty()) << path;
  return m;
}

TEST(Samples, StillImagesMatchTheGenerator) {
  for (const std::string name : {"sphere-plate", "lettered-dome", "vase"}) {
    SCOPED_TRACE(name);
    const Scene s = make_scene(name);
    const cv::Mat image = read(samples_dir() / (name + ".png"));
    const cv::Mat depth = read(samples_dir() / (name + "-depth.png"));
    const cv::Mat mask = read(samples_dir() / (name + "-mask.png"));
    ASSERT_EQ(image.type(), CV_8UC3);
    ASSERT_EQ(depth.type(), CV_16U);
    ASSERT_EQ(mask.type(), CV_8U);
    EXPECT_EQ(cv::norm(image, s.image, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(mask, s.mask, cv::NORM_INF), 0.0);
    cv::Mat px;
    depth.convertTo(px, CV_32F, 1.0 / png_depth_per_px);
    EXPECT_LE(cv::norm(px, s.depth, cv::NORM_INF), 0.005 + 1e-4);
  }
}

TEST(Samples, ReplayHasTwelveDifferentFramesOfTwoScenes) {
  cv::Mat previous;
  for (int i = 1; i <= 12; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%04d.png", i);
    SCOPED_TRACE(name);
    const cv::Mat frame = read(samples_dir() / "replay" / name);
    ASSERT_EQ(frame.type(), CV_8UC3);
    ASSERT_EQ(frame.size(), cv::Size(640, 480));
    // Frame i shows step (i - 1) % 6 of the plate (1-6) or the dome (7-12); see make-samples.
    const int step = (i - 1) % 6;
    SceneOptions options;
    options.offset = {step * 6.0 - 15, step * 2.0 - 5};
    const Scene s = make_scene(i <= 6 ? "sphere-plate" : "lettered-dome", options);
    EXPECT_EQ(cv::norm(frame, s.image, cv::NORM_INF), 0.0);
    if (!previous.empty()) {
      EXPECT_GT(cv::norm(frame, previous, cv::NORM_L1), 0.0);
    }
    previous = frame;
  }
  EXPECT_FALSE(fs::exists(samples_dir() / "replay" / "frame-0013.png"));
}

TEST(Samples, StaySmall) {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::recursive_directory_iterator(samples_dir())) {
    if (entry.is_regular_file()) total += entry.file_size();
  }
  EXPECT_LT(total, 3u << 20);  // well under the 5 MB budget
}

}  // namespace
}  // namespace shadescan::synth
