// `shadescan eval` as a user runs it: real binary, real files, exit codes.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "support/run_command.hpp"

namespace shadescan {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

using test::run_shadescan;

TEST(EvalCli, WritesTheTableCsvChartAndRenders) {
  TempDir dir;
  const auto out = dir / "results";
  const auto r = run_shadescan({"eval", "--scenes", "sphere-plate", "--modes", "value,paper",
                                "--out", out.string(), "--renders", "--views", "front,iso"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| sphere-plate |"), std::string::npos) << r.out;

  const std::string csv = test::read_file(out / "eval.csv");
  std::istringstream lines(csv);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  // Clean and kiosk side by side, the default: a row per scene, mode and capture.
  ASSERT_EQ(rows.size(), 5u) << csv;
  EXPECT_EQ(rows[0], "scene,mode,nrmse,correlation,vertices,ms,error,capture,iou,lamp_error_deg");
  EXPECT_EQ(rows[1].rfind("sphere-plate,value,0.3", 0), 0u) << rows[1];  // ~0.31
  EXPECT_EQ(rows[2].rfind("sphere-plate,paper,0.0", 0), 0u) << rows[2];  // ~0.02
  EXPECT_NE(rows[1].find(",clean,0.9"), std::string::npos) << rows[1];   // IoU ~0.99
  EXPECT_EQ(rows[3].rfind("sphere-plate,value,", 0), 0u) << rows[3];
  EXPECT_NE(rows[3].find(",kiosk,0.9"), std::string::npos) << rows[3];
  // The paper's Fig. 2 fix does not survive the kiosk's lamp, noise and JPEG (issue 9): paper's
  // NRMSE goes from ~0.02 to ~0.2.
  EXPECT_EQ(rows[4].rfind("sphere-plate,paper,0.", 0), 0u) << rows[4];
  EXPECT_NE(rows[4].rfind("sphere-plate,paper,0.0", 0), 0u) << rows[4];
  EXPECT_NE(r.out.find("| scene | value clean | value kiosk | paper clean | paper kiosk |"),
            std::string::npos)
      << r.out;

  EXPECT_EQ(test::read_file(out / "eval.md"), r.out.substr(r.out.find("| scene |")));
  const cv::Mat chart = cv::imread((out / "eval-chart.png").string());
  EXPECT_GT(chart.cols, 200);
  for (const char* name : {"sphere-plate-value-front.png", "sphere-plate-paper-iso.png",
                           "sphere-plate-kiosk-paper-front.png"}) {
    const cv::Mat picture = cv::imread((out / "renders" / name).string());
    EXPECT_EQ(picture.size(), cv::Size(640, 480)) << name;
  }
  // Nothing half-written is left behind.
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
}

TEST(EvalCli, OneCaptureAloneGivesItsRowsOnly) {
  TempDir dir;
  const auto out = dir / "results";
  const auto r = run_shadescan({"eval", "--scenes", "two-objects", "--modes", "value", "--capture",
                                "kiosk", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = test::read_file(out / "eval.csv");
  EXPECT_EQ(csv.find(",clean,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("two-objects,value,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",kiosk,"), std::string::npos) << csv;
  EXPECT_NE(r.out.find("| scene | value |"), std::string::npos) << r.out;
}

TEST(EvalCli, KioskPartsSwitchedOffAndFootprintPictures) {
  TempDir dir;
  const auto out = dir / "results";
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"eval",       "--scenes",    "sphere-plate", "--modes",
                                  "inflation",  "--capture",   "kiosk",        "--out",
                                  out.string(), "--footprints"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_shadescan(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return test::read_file(out / "eval.csv");
  };
  const std::string full = run({});
  const cv::Mat picture =
      cv::imread((out / "footprints" / "sphere-plate-kiosk-inflation.png").string());
  ASSERT_EQ(picture.size(), cv::Size(640, 480));
  // Mostly grey (the footprint and the truth agree), the rest white backdrop, red or blue.
  cv::Mat grey;
  cv::inRange(picture, cv::Scalar(160, 160, 160), cv::Scalar(160, 160, 160), grey);
  EXPECT_GT(cv::countNonZero(grey), 10000);
  // Every part off is another picture, so other figures; a row all the same.
  const std::string plain = run({"--kiosk-off", "tilt,ambient,noise,jpeg,falloff"});
  EXPECT_NE(plain, full);
  EXPECT_NE(plain.find("sphere-plate,inflation,"), std::string::npos) << plain;
  EXPECT_EQ(run_shadescan({"eval", "--kiosk-off", "fog", "--out", (dir / "x").string()}).exit_code,
            2);
  EXPECT_FALSE(fs::exists(dir / "x"));
}

// --neutral paints every object in the paper's own colour: the colour test alone finds none of
// them (no object); the backdrop outline finds the dome by its sharp edge, as Canny does.
TEST(EvalCli, ObjectsInThePapersOwnColour) {
  TempDir dir;
  const auto out = dir / "results";
  const auto r =
      run_shadescan({"eval", "--scenes", "two-colour-dome", "--modes", "color-sfs", "--capture",
                     "kiosk", "--neutral", "0.55", "--pictures", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The dome (teal and orange of its own) is painted in the paper's chromaticity: on either half
  // the same as on the paper in the corner.
  const cv::Mat picture = cv::imread((out / "pictures" / "two-colour-dome-kiosk.png").string());
  ASSERT_FALSE(picture.empty());
  const auto chroma = [&](int x, int y) {
    const cv::Scalar m = cv::mean(picture(cv::Rect(x - 2, y - 2, 5, 5)));
    const double sum = m[0] + m[1] + m[2];
    return cv::Vec2d(m[0] / sum, m[1] / sum);
  };
  for (const cv::Point at : {cv::Point(260, 200), cv::Point(380, 280)})
    EXPECT_LT(cv::norm(chroma(at.x, at.y) - chroma(20, 20)), 0.01) << at;
  const std::string csv = test::read_file(out / "eval.csv");
  EXPECT_NE(csv.find("two-colour-dome,color-sfs,0."), std::string::npos) << csv;  // a model
  EXPECT_NE(csv.find(",kiosk,0.99"), std::string::npos) << csv;  // footprint IoU ~0.996
  // A share outside (0, 1.25], or the clean capture (the paper there is white), is usage.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--capture", "kiosk", "--neutral", "1.5"},
        std::vector<std::string>{"--neutral", "0.5"}}) {
    std::vector<std::string> args{"eval", "--scenes", "vase", "--out", (dir / "x").string()};
    args.insert(args.end(), bad.begin(), bad.end());
    EXPECT_EQ(run_shadescan(args).exit_code, 2);
  }
  EXPECT_FALSE(fs::exists(dir / "x"));
}

TEST(EvalCli, UnknownSceneOrModeIsUsageAndWritesNothing) {
  TempDir dir;
  const auto out = dir / "results";
  EXPECT_EQ(run_shadescan({"eval", "--scenes", "teapot", "--out", out.string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"eval", "--modes", "magic", "--out", out.string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"eval", "--size", "64", "--out", out.string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"eval", "--capture", "studio", "--out", out.string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"eval", "--jpeg", "101", "--out", out.string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"eval", "--jpeg", "-1", "--out", out.string()}).exit_code, 2);
  EXPECT_EQ(run_shadescan({"eval", "--set", "sfs_downsample=0", "--out", out.string()}).exit_code,
            2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(EvalCli, AnUnwritableOutputIsAnIoError) {
  TempDir dir;
  const auto blocker = dir / "file";
  { std::ofstream(blocker) << "x"; }
  const auto r = run_shadescan(
      {"eval", "--scenes", "vase", "--modes", "value", "--out", (blocker / "sub").string()});
  EXPECT_EQ(r.exit_code, 5) << r.err;
}

}  // namespace
}  // namespace shadescan
