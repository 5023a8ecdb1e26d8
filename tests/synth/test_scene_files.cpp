// Scene files round-trip through OpenCV exactly (float TIFF, EXR) or to 1/100 px (16-bit PNG),
// and a failed write leaves nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "base/error.hpp"
#include "support/error_kind.hpp"
#include "synth/scene.hpp"
#include "synth/scene_files.hpp"

namespace shadescan::synth {
namespace {

namespace fs = std::filesystem;

class SceneFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("shadescan-synth-files-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int files_in_dir() const {
    return static_cast<int>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(SceneFilesTest, WritesPictureDepthAndMaskThatReadBackExactly) {
  const Scene s = make_scene("vase", cv::Size(320, 240));
  write_scene_files(s, {dir_ / "v.png", dir_ / "v.tiff", dir_ / "m.png"});
  EXPECT_EQ(files_in_dir(), 3);  // no temporary files left over

  const cv::Mat image = cv::imread((dir_ / "v.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(image, s.image, cv::NORM_INF), 0.0);
  const cv::Mat depth = cv::imread((dir_ / "v.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32F);
  EXPECT_EQ(cv::norm(depth, s.depth, cv::NORM_INF), 0.0);
  const cv::Mat mask = cv::imread((dir_ / "m.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_8U);
  EXPECT_EQ(cv::norm(mask, s.mask, cv::NORM_INF), 0.0);
}

TEST_F(SceneFilesTest, DepthAsPng16HoldsHundredthsOfAPixel) {
  const Scene s = make_scene("sphere-plate", cv::Size(320, 240));
  write_scene_files(s, {{}, dir_ / "d.png16", {}});
  write_scene_files(s, {{}, dir_ / "d.png", {}});
  for (const char* name : {"d.png16", "d.png"}) {
    const cv::Mat raw = cv::imread((dir_ / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_16U) << name;
    cv::Mat px;
    raw.convertTo(px, CV_32F, 1.0 / png_depth_per_px);
    EXPECT_LE(cv::norm(px, s.depth, cv::NORM_INF), 0.005 + 1e-6) << name;
    // Plate at 0.1 u = 24 px here: 2400 hundredths.
    EXPECT_EQ(raw.at<unsigned short>(40, 80), 2400) << name;
  }
}

TEST_F(SceneFilesTest, DepthAsExrIsExact) {
  const Scene s = make_scene("concave", cv::Size(160, 120));
  write_scene_files(s, {{}, dir_ / "d.exr", {}});
  const cv::Mat depth = cv::imread((dir_ / "d.exr").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32F);
  EXPECT_EQ(cv::norm(depth, s.depth, cv::NORM_INF), 0.0);
}

TEST_F(SceneFilesTest, BadRequestsWriteNothing) {
  const Scene s = make_scene("patches", cv::Size(160, 120));
  // A depth extension that holds no float, after a valid picture: the picture is not written.
  EXPECT_EQ(test::thrown_kind([&] {
              write_scene_files(s, {dir_ / "a.png", dir_ / "d.jpg", {}});
            }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] {
              write_scene_files(s, {dir_ / "a.nope", {}, {}});
            }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] {
              write_scene_files(s, {dir_ / "a.png", {}, dir_ / "a.png"});
            }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] {
              write_scene_files(s, {dir_ / "a.png", {}, dir_ / "." / "a.png"});
            }),
            ErrorKind::usage);
  fs::create_directory(dir_ / "sub.png");
  EXPECT_EQ(test::thrown_kind([&] {
              write_scene_files(s, {dir_ / "a.png", {}, dir_ / "sub.png"});
            }),
            ErrorKind::usage);
  fs::remove(dir_ / "sub.png");
  // A directory that does not exist, after a valid one: neither file appears.
  EXPECT_EQ(test::thrown_kind([&] {
              write_scene_files(s, {dir_ / "a.png", {}, dir_ / "no" / "m.png"});
            }),
            ErrorKind::io);
  EXPECT_EQ(files_in_dir(), 0);
}

TEST_F(SceneFilesTest, ReplacesAnExistingFileWhole) {
  write_scene_files(make_scene("vase", cv::Size(320, 240)), {dir_ / "x.png", {}, {}});
  const Scene small = make_scene("vase", cv::Size(64, 48));
  write_scene_files(small, {dir_ / "x.png", {}, {}});
  const cv::Mat image = cv::imread((dir_ / "x.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(image.size(), cv::Size(64, 48));
  EXPECT_EQ(files_in_dir(), 1);
}

TEST(DepthEncoding, RefusesDepthsBeyondThePngRange) {
  cv::Mat deep(4, 4, CV_32F, cv::Scalar(700.0));
  EXPECT_THROW(encode_depth(deep, "d.png16"), Error);
  cv::Mat fine(4, 4, CV_32F, cv::Scalar(655.0));
  EXPECT_FALSE(encode_depth(fine, "d.png16").empty());
}

}  // namespace
}  // namespace shadescan::synth
