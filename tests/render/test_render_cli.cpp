// `shadescan render` as a user runs it.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "io/model.hpp"
#include "io/model_files.hpp"
#include "pipeline/reconstruct.hpp"
#include "support/run_command.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

using test::run_shadescan;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    Params p;
    p.mode = "color-sfs";
    const auto r = reconstruct(synth::sphere_plate().image, p);
    write_model(build_model(r), dir_.path(), "sphere", "ply", {});
  }
  TempDir dir_;
};

TEST_F(RenderCli, DrawsEachView) {
  // Least share of the picture the model covers: the square plate fills the front; from the
  // side only the cap's 96 px relief shows beside the plate's edge.
  const std::vector<std::pair<std::string, double>> views{
      {"front", 0.25}, {"side", 0.05}, {"iso", 0.15}};
  for (const auto& [view, share] : views) {
    const auto png = dir_ / (view + ".png");
    const auto r = run_shadescan({"render", (dir_ / "sphere.ply").string(), "-o", png.string(),
                                  "--view", view, "--size", "320x240"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const cv::Mat img = cv::imread(png.string());
    ASSERT_EQ(img.size(), cv::Size(320, 240)) << view;
    cv::Mat ground;
    cv::inRange(img, cv::Scalar(235, 235, 235), cv::Scalar(235, 235, 235), ground);
    const double covered =
        static_cast<double>(img.total() - cv::countNonZero(ground)) / img.total();
    EXPECT_GT(covered, share) << view;
  }
}

TEST_F(RenderCli, ErrorsHaveTheirExitCodes) {
  const auto model = (dir_ / "sphere.ply").string();
  const auto out = (dir_ / "out.png").string();
  EXPECT_EQ(run_shadescan({"render", model, "-o", out, "--view", "top"}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"render", model, "-o", (dir_ / "out.jpg").string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"render", model, "-o", out, "--size", "0x10"}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"render", (dir_ / "none.ply").string(), "-o", out}).exit_code, 3);
  {
    std::ofstream junk(dir_ / "junk.ply");
    junk << "ply\nthis is not a model\n";
  }
  EXPECT_EQ(run_shadescan({"render", (dir_ / "junk.ply").string(), "-o", out}).exit_code, 3);
  EXPECT_EQ(run_shadescan({"render", model, "-o", (dir_ / "no/dir/out.png").string()}).exit_code,
            5);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace shadescan
