// The built `shadescan synth` binary: writes what the library renders, and exits 2 on usage
// errors without leaving files behind.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"
#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

namespace fs = std::filesystem;

fs::path cli_path() { return test::binary_path("cli/shadescan"); }

// Runs the CLI with stdout and stderr captured.
test::CommandResult run_cli(std::vector<std::string> args) {
  args.insert(args.begin(), cli_path().string());
  return test::run_command(args);
}

class SynthCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(cli_path())) << cli_path() << " not built";
    fs::create_directories(dir_ / "out");
  }
  std::string out(const char* name) const { return (dir_ / "out" / name).string(); }
  bool out_empty() const { return fs::is_empty(dir_ / "out"); }
  test::TempDir dir_;
};

TEST_F(SynthCli, WritesImageDepthAndMaskOfTheScene) {
  const test::CommandResult run =
      run_cli({"synth", "lettered-dome", "-o", out("d.png"), "--depth", out("d.tiff"), "--mask",
               out("m.png"), "--size", "320x240"});
  ASSERT_EQ(run.exit_code, 0);
  const Scene expected = make_scene("lettered-dome", cv::Size(320, 240));
  const cv::Mat image = cv::imread(out("d.png"), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread(out("d.tiff"), cv::IMREAD_UNCHANGED);
  const cv::Mat mask = cv::imread(out("m.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC3);
  ASSERT_EQ(depth.type(), CV_32F);
  ASSERT_EQ(mask.type(), CV_8U);
  EXPECT_EQ(image.size(), cv::Size(320, 240));
  EXPECT_EQ(cv::norm(image, expected.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(depth, expected.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(mask, expected.mask, cv::NORM_INF), 0.0);
  // Dome height 0.4 u = 96 px at 320x240, reached near the centre.
  double top = 0;
  cv::minMaxLoc(depth, nullptr, &top);
  EXPECT_NEAR(top, 96.0, 0.1);
}

TEST_F(SynthCli, DefaultSizeIs640x480AndOffsetMovesTheObject) {
  ASSERT_EQ(run_cli({"synth", "vase", "-o", out("a.png"), "--mask", out("a_mask.png")}).exit_code,
            0);
  ASSERT_EQ(run_cli({"synth", "vase", "-o", out("b.png"), "--mask", out("b_mask.png"), "--offset",
                     "10,0"})
                .exit_code,
            0);
  const cv::Mat a = cv::imread(out("a_mask.png"), cv::IMREAD_UNCHANGED);
  const cv::Mat b = cv::imread(out("b_mask.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(a.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::norm(a(cv::Rect(0, 0, 630, 480)), b(cv::Rect(10, 0, 630, 480)), cv::NORM_INF), 0.0);
}

TEST_F(SynthCli, ListsScenes) {
  const test::CommandResult run = run_cli({"synth", "--list"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out,
            "sphere-plate\nlettered-dome\nvase\npatches\nconcave\ntwo-objects\ntwo-colour-dome\n");
  EXPECT_EQ(run_cli({"synth", "--help"}).exit_code, 0);
}

TEST_F(SynthCli, UsageErrorsExit2AndWriteNothing) {
  EXPECT_EQ(run_cli({"synth", "teapot", "-o", out("t.png")}).exit_code, 2);
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--size", "640"}).exit_code, 2);
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--size", "0x480"}).exit_code, 2);
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--size", "64x48junk"}).exit_code, 2);
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--depth", out("d.jpg")}).exit_code, 2);
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--noise", "-1"}).exit_code, 2);
  EXPECT_EQ(run_cli({"synth", "vase"}).exit_code, 2);  // no -o
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--bogus"}).exit_code, 2);
  EXPECT_TRUE(out_empty());
}

TEST_F(SynthCli, AnUnwritableOutputExits5AndLeavesEveryOutputAsItWas) {
  { std::ofstream(out("v.png")) << "old"; }
  EXPECT_EQ(run_cli({"synth", "vase", "-o", out("v.png"), "--depth", out("v.tiff"), "--mask",
                     (dir_ / "missing" / "m.png").string()})
                .exit_code,
            5);
  std::ifstream in(out("v.png"));
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");  // not replaced by the new picture
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "out"), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace shadescan::synth
