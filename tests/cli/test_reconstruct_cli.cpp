#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "io/model_files.hpp"
#include "support/run_command.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

using test::run_shadescan;

class ReconstructCli : public ::testing::Test {
 protected:
  void SetUp() override {
    image_ = dir_ / "sphere.png";
    ASSERT_TRUE(cv::imwrite(image_.string(), synth::sphere_plate().image));
  }
  // Every file in the test directory other than the inputs the test made.
  std::vector<std::string> outputs() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_.path())) {
      const auto name = e.path().filename().string();
      if (!inputs_.count(name) && name != "sphere.png") out.push_back(name);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  fs::path input(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    inputs_.insert(name);
    return dir_ / name;
  }
  void expect_fails_with(int code, std::vector<std::string> args) {
    const auto r = run_shadescan(args);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_EQ(outputs(), std::vector<std::string>{}) << "a failed run left files behind";
  }

  TempDir dir_;
  fs::path image_;
  std::set<std::string> inputs_;
};

TEST_F(ReconstructCli, WritesEveryFormat) {
  for (const std::string ext : {"om", "ply", "stl", "glb"}) {
    const auto out = dir_ / ("model." + ext);
    const auto r = run_shadescan({"reconstruct", image_.string(), "-o", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "stderr must stay clean (OpenMesh chatter)";
    EXPECT_GT(fs::file_size(out), 1000u) << ext;
  }
  const auto r = run_shadescan({"reconstruct", image_.string(), "-o", (dir_ / "m.obj").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"m.mtl", "m.obj", "m.png", "model.glb", "model.om",
                                                 "model.ply", "model.stl"}));
}

TEST_F(ReconstructCli, OmModelMatchesTheJsonSummary) {
  const auto out = dir_ / "model.om";
  const auto r = run_shadescan({"reconstruct", image_.string(), "-o", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const Model m = read_model(out);
  EXPECT_EQ(j["vertices"].get<std::size_t>(), m.n_vertices());
  EXPECT_EQ(j["faces"].get<std::size_t>(), m.n_faces());
  EXPECT_GT(m.n_faces(), 1000u);
  EXPECT_EQ(j["mode"], "paper");
  EXPECT_EQ(j["clusters"].size(), 3u);
  EXPECT_TRUE(j["delta"].is_number());
  for (const char* stage :
       {"contour", "vertices", "mesh", "intensity", "flat_regions", "cutting", "median_smooth"}) {
    EXPECT_TRUE(j["timings_ms"].contains(stage)) << stage;
  }
}

// Issue 11 (low): --json with a non-UTF-8 output path wrote the model, then failed on the JSON.
TEST_F(ReconstructCli, JsonWithANonUtf8OutputPathSucceeds) {
  const auto out = dir_ /
                   "mod\xff"
                   "el.ply";
  const auto r = run_shadescan({"reconstruct", image_.string(), "-o", out.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outputs"][0].get<std::string>(), (dir_ / "mod\xef\xbf\xbd"
                                                        "el.ply")
                                                    .string());
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(ReconstructCli, ModeAndSetChangeTheResult) {
  const auto a = run_shadescan({"reconstruct", image_.string(), "-o", (dir_ / "a.om").string(),
                                "--mode", "value", "--json"});
  const auto b = run_shadescan({"reconstruct", image_.string(), "-o", (dir_ / "b.om").string(),
                                "--set", "grid_step=20", "--set", "dp_epsilon=3", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["mode"], "value");
  EXPECT_FALSE(ja["timings_ms"].contains("cutting"));
  EXPECT_LT(jb["vertices"].get<int>() * 3, ja["vertices"].get<int>());
}

// work_pixels below the frame's: the outline is found on the frame reduced twice, the grid
// counts its pixels (a quarter of the vertices inside), the model stays in the frame's pixels.
TEST_F(ReconstructCli, WorkPixelsReduceTheFrameTheOutlineIsFoundOn) {
  const auto a = run_shadescan({"reconstruct", image_.string(), "-o", (dir_ / "a.om").string(),
                                "--mode", "color-sfs", "--json"});
  const auto b = run_shadescan({"reconstruct", image_.string(), "-o", (dir_ / "b.om").string(),
                                "--mode", "color-sfs", "--set", "work_pixels=76800", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["work_factor"], 1);
  EXPECT_EQ(jb["work_factor"], 2);
  EXPECT_EQ(jb["width"], 640);
  EXPECT_LT(jb["vertices"].get<int>() * 2, ja["vertices"].get<int>());
  const auto box = [](const nlohmann::json& j) { return j["object_list"][0]["bbox"]; };
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(box(jb)[i].get<int>(), box(ja)[i].get<int>(), 2) << i;
}

TEST_F(ReconstructCli, MaskReplacesTheContour) {
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8U);
  mask(cv::Rect(200, 150, 100, 100)).setTo(255);
  const auto mask_path = dir_ / "mask.png";
  ASSERT_TRUE(cv::imwrite(mask_path.string(), mask));
  inputs_.insert("mask.png");
  const auto r = run_shadescan({"reconstruct", image_.string(), "-o", (dir_ / "m.ply").string(),
                                "--mask", mask_path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Model m = read_model(dir_ / "m.ply");
  for (auto v : m.vertices()) {
    EXPECT_GE(m.point(v)[0], 199);
    EXPECT_LE(m.point(v)[0], 300);
  }
}

TEST_F(ReconstructCli, UsageErrorsExitTwo) {
  const auto out = (dir_ / "m.om").string();
  expect_fails_with(2, {"reconstruct", image_.string()});
  expect_fails_with(2, {"reconstruct", image_.string(), "-o", out, "--mode", "nope"});
  expect_fails_with(2, {"reconstruct", image_.string(), "-o", out, "--set", "grid_step=0"});
  expect_fails_with(2, {"reconstruct", image_.string(), "-o", out, "--set", "bogus=1"});
  expect_fails_with(2, {"reconstruct", image_.string(), "-o", (dir_ / "m.xyz").string()});
  // A picture is not a model: previews are the daemon's "png" and `shadescan render`.
  expect_fails_with(2, {"reconstruct", image_.string(), "-o", (dir_ / "m.png").string()});
  expect_fails_with(2, {"frobnicate"});
}

// A picture of the empty backdrop that is missing, not an image or of another size than the
// frame is a usage error naming it (issue 9).
TEST_F(ReconstructCli, BadBackgroundExitsTwo) {
  const auto out = (dir_ / "m.om").string();
  const std::vector<std::string> base = {"reconstruct", image_.string(), "-o",   out,
                                         "--mode",      "color-sfs",     "--set"};
  auto with = [&](const std::string& set) {
    auto a = base;
    a.push_back(set);
    return a;
  };
  expect_fails_with(2, with("background=" + (dir_ / "none.png").string()));
  expect_fails_with(2, with("background=" + input("bg.png", "not a picture").string()));
  const auto small = dir_ / "small.png";
  ASSERT_TRUE(cv::imwrite(small.string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(255))));
  inputs_.insert("small.png");
  const auto r = run_shadescan(with("background=" + small.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("background is 64x48"), std::string::npos) << r.err;
  // The right size: accepted, and the objects are listed with their areas.
  const auto good = dir_ / "good.png";
  ASSERT_TRUE(cv::imwrite(good.string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(255))));
  inputs_.insert("good.png");
  auto args = with("background=" + good.string());
  args.push_back("--json");
  const auto ok = run_shadescan(args);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("\"object_list\""), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("\"area_px\""), std::string::npos) << ok.out;
}

TEST_F(ReconstructCli, BadInputsExitThree) {
  const auto out = (dir_ / "m.om").string();
  std::vector<unsigned char> png;
  cv::imencode(".png", synth::sphere_plate().image, png);
  const std::string bytes(png.begin(), png.end());
  expect_fails_with(3, {"reconstruct", (dir_ / "missing.png").string(), "-o", out});
  expect_fails_with(3, {"reconstruct", input("empty.png", "").string(), "-o", out});
  expect_fails_with(
      3, {"reconstruct", input("text.png", "hello, not an image\n").string(), "-o", out});
  expect_fails_with(
      3, {"reconstruct", input("cut.png", bytes.substr(0, bytes.size() / 2)).string(), "-o", out});
  expect_fails_with(3, {"reconstruct", image_.string(), "-o", out, "--set", "max_pixels=300000"});
  expect_fails_with(3, {"reconstruct", dir_.path().string(), "-o", out});
}

TEST_F(ReconstructCli, BlankImageExitsFour) {
  const auto blank = dir_ / "blank.png";
  ASSERT_TRUE(cv::imwrite(blank.string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(255, 255, 255))));
  inputs_.insert("blank.png");
  expect_fails_with(4, {"reconstruct", blank.string(), "-o", (dir_ / "m.om").string()});
}

TEST_F(ReconstructCli, HelpForEveryCommand) {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--help"}, {"reconstruct", "--help"}}) {
    const auto r = run_shadescan(args);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace shadescan
