// The configuration file: the documented default parses to the defaults, every key lands in its
// struct, and every bad key or value is refused with the key's name (and line).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "base/error.hpp"
#include "config/config.hpp"

namespace shadescan {
namespace {

std::string default_file() {
  std::ifstream in(std::string(SHADESCAN_TEST_SOURCE_DIR) + "/config/shadescan.toml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of a configuration parse_config refuses (a test failure if it accepts it).
std::string refused(const std::string& text) {
  try {
    parse_config(text, "k.toml");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::config);
    return std::string(e.what());
  }
  ADD_FAILURE() << "accepted: " << text;
  return std::string();
}

// The shipped file sets one pipeline key, the mode best on the benchmark's kiosk renders (issue
// 9); every other key is the pipeline's default.
Params shipped_pipeline() {
  Params p;
  p.mode = "color-sfs";
  return p;
}

TEST(Config, DocumentedDefaultFileGivesTheDefaults) {
  const std::string text = default_file();
  ASSERT_FALSE(text.empty());
  const Config c = parse_config(text, "shadescan.toml");
  const Config d = parse_config("", "empty.toml");
  EXPECT_EQ(c.source.kind, SourceKind::watch);
  EXPECT_TRUE(same_source(c.source, d.source));
  EXPECT_EQ(c.output.spool, "/var/spool/shadescan");
  EXPECT_EQ(c.output.formats, std::vector<std::string>{"om"});
  EXPECT_EQ(c.output.keep, 1000);
  EXPECT_EQ(c.output.preview_size, cv::Size(480, 360));
  EXPECT_EQ(d.output.preview_size, cv::Size(480, 360));
  EXPECT_EQ(describe(c.pipeline), describe(shipped_pipeline()));
  EXPECT_EQ(c.pipeline.mode, "color-sfs");
  EXPECT_EQ(describe(d.pipeline), describe(Params{}));
  EXPECT_EQ(inbox_path(c), "/var/spool/shadescan/inbox");
  EXPECT_EQ(metrics_path(c), "/var/spool/shadescan/metrics.prom");
  EXPECT_EQ(metrics_path(d), "/var/spool/shadescan/metrics.prom");
}

// The documented file shows output.metrics commented out with its default, since that follows
// output.spool; uncommented, it must be the same default.
TEST(Config, DocumentedDefaultFileShowsTheMetricsDefault) {
  const std::string text = default_file();
  const std::string line = "# metrics = \"/var/spool/shadescan/metrics.prom\"\n";
  ASSERT_NE(text.find("\n" + line), std::string::npos);
  std::string uncommented = text;
  uncommented.replace(uncommented.find("\n" + line) + 1, 2, "");
  // Not probed: the spool of the documented file need not exist where the tests run.
  const Config c = parse_config(uncommented, "uncommented.toml", false);
  EXPECT_EQ(c.output.metrics, "/var/spool/shadescan/metrics.prom");
  EXPECT_EQ(metrics_path(c), metrics_path(parse_config(text, "shadescan.toml")));
}

// output.metrics follows output.spool unless set; when set it is probed at start, so that an
// unwritable path stops the daemon naming the file, line and key (issue 13).
TEST(Config, MetricsFollowsTheSpoolAndIsProbedWhenSet) {
  namespace fs = std::filesystem;
  EXPECT_EQ(metrics_path(parse_config("[output]\nspool = \"s\"\n", "k.toml")), "s/metrics.prom");
  std::string made = ::testing::TempDir() + "/shadescan-metrics-XXXXXX";
  ASSERT_NE(::mkdtemp(made.data()), nullptr);
  const fs::path dir = made;
  const auto with = [](const std::string& metrics, const std::string& spool = "spool") {
    return "[output]\nmetrics = \"" + metrics + "\"\nspool = \"" + spool + "\"\n";
  };
  const Config c = parse_config(with((dir / "m.prom").string()), "k.toml");
  EXPECT_EQ(metrics_path(c), dir / "m.prom");
  EXPECT_TRUE(fs::is_empty(dir));  // the probe's file removed, the metrics not yet written
  // A file directly in a spool still to be created: the daemon creates and checks the spool.
  const Config fresh = parse_config(
      with((dir / "new-spool" / "m.prom").string(), (dir / "new-spool/").string()), "k.toml");
  EXPECT_EQ(metrics_path(fresh), dir / "new-spool" / "m.prom");
  EXPECT_FALSE(fs::exists(dir / "new-spool"));
  // shadescan grab reads the configuration without the daemon's files.
  EXPECT_NO_THROW(parse_config(with("/nonexistent/m.prom"), "k.toml", false));

  fs::create_directory(dir / "folder");
  for (const auto& [metrics, why] : {
           std::pair{std::string("/nonexistent/m.prom"), "cannot create a file in /nonexistent"},
           std::pair{(dir / "new-spool" / "m.prom").string(), "new-spool: No such file"},
           std::pair{(dir / "folder").string(), "is a directory"},
           // sysfs refuses new files even to root, for whom permission bits are no obstacle.
           std::pair{std::string("/sys/shadescan.prom"), "/sys"},
           std::pair{(dir / "folder/").string(), "must name a file"},
           std::pair{std::string(""), "must not be empty"},
       }) {
    const std::string e = refused(with(metrics));
    EXPECT_EQ(e.rfind("k.toml:2: output.metrics: ", 0), 0u) << e;
    EXPECT_NE(e.find(why), std::string::npos) << e;
  }
  EXPECT_EQ(refused("[output]\nmetrics = 3\n"), "k.toml:2: output.metrics: must be a string");
  fs::remove_all(dir);
}

// Issue 13: "glb" and "png" (the preview) are formats of the spool; preview_size its size.
TEST(Config, GlbPngAndThePreviewSize) {
  const Config c = parse_config(
      "[output]\nformats = [\"ply\", \"glb\", \"png\"]\npreview_size = \"640x480\"\n", "t.toml");
  EXPECT_EQ(c.output.formats, (std::vector<std::string>{"ply", "glb", "png"}));
  EXPECT_EQ(c.output.preview_size, cv::Size(640, 480));
  EXPECT_EQ(parse_config("[output]\npreview_size = \"16x8192\"\n", "t.toml").output.preview_size,
            cv::Size(16, 8192));
  // The obj's texture is <id>.png only when the preview is not asked for.
  EXPECT_EQ(parse_config("[output]\nformats = [\"obj\", \"glb\"]\n", "t.toml").output.formats,
            (std::vector<std::string>{"obj", "glb"}));
}

// The [pipeline] keys are documented commented out, so that the file never overrides a default
// the pipeline changes; uncommented, they must still be every key with exactly its default.
TEST(Config, DocumentedDefaultFileListsEveryPipelineKeyWithItsDefault) {
  std::istringstream in(default_file());
  std::string text, line;
  bool in_pipeline = false;
  while (std::getline(in, line)) {
    if (line.starts_with("[")) in_pipeline = line == "[pipeline]";
    if (in_pipeline && line.starts_with("# ") && line.size() > 2 && std::islower(line[2]) &&
        line.find(" = ") != std::string::npos)
      line = line.substr(2);
    text += line + "\n";
  }
  for (const ParamInfo& p : param_keys())
    EXPECT_NE(text.find("\n" + p.key + " = "), std::string::npos) << p.key << " is not documented";
  const Config c = parse_config(text, "uncommented.toml");
  EXPECT_EQ(describe(c.pipeline), describe(shipped_pipeline()));
}

// pipeline.background is read at start: a missing file, or one of another size than the
// camera's frames, stops the daemon naming the file, line and key (issue 9).
TEST(Config, BackgroundIsReadAtStartAndRefusedNamingTheKey) {
  const std::string dir = ::testing::TempDir();
  const std::string good = dir + "/shadescan-bg-640x480.png";
  ASSERT_TRUE(cv::imwrite(good, cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 210, 220))));
  const Config c = parse_config("[pipeline]\nbackground = \"" + good + "\"\n", "k.toml");
  ASSERT_EQ(c.background.size(), cv::Size(640, 480));
  EXPECT_EQ(c.background.at<cv::Vec3b>(0, 0), cv::Vec3b(200, 210, 220));
  const std::string missing = refused("[pipeline]\nbackground = \"/nonexistent/bg.png\"\n");
  EXPECT_NE(missing.find("k.toml:2: pipeline.background"), std::string::npos) << missing;
  EXPECT_NE(missing.find("/nonexistent/bg.png"), std::string::npos) << missing;
  const std::string sized = refused(
      "[source]\nkind = \"v4l2\"\nwidth = 1280\nheight = 720\n"
      "[pipeline]\nbackground = \"" +
      good + "\"\n");
  EXPECT_NE(sized.find("pipeline.background"), std::string::npos) << sized;
  EXPECT_NE(sized.find("640x480, the camera's frames 1280x720"), std::string::npos) << sized;
  std::remove(good.c_str());
}

TEST(Config, KeysLandInTheirStructs) {
  const Config c = parse_config(R"(
[source]
kind = "replay"
path = "frames"
fps = 12.5
loop = 0
live = true
max_fps = 4
[pipeline]
canny_low = 10
grid_step = 7
intensity = "gray"
median_radius = 7.5
[output]
spool = "spool"
formats = ["ply", "stl"]
keep = 0
)",
                                "t.toml");
  EXPECT_EQ(c.source.kind, SourceKind::replay);
  EXPECT_EQ(c.source.path, "frames");
  EXPECT_DOUBLE_EQ(c.source.fps, 12.5);
  EXPECT_EQ(c.source.loop, 0);
  EXPECT_TRUE(c.source.live);
  EXPECT_DOUBLE_EQ(c.source.max_fps, 4);
  EXPECT_DOUBLE_EQ(c.pipeline.canny_low, 10);
  EXPECT_EQ(c.pipeline.grid_step, 7);
  EXPECT_EQ(c.pipeline.intensity, "gray");
  EXPECT_DOUBLE_EQ(c.pipeline.median_radius, 7.5);
  EXPECT_EQ(c.output.spool, "spool");
  EXPECT_EQ(c.output.formats, (std::vector<std::string>{"ply", "stl"}));
  EXPECT_EQ(c.output.keep, 0);
  EXPECT_EQ(inbox_path(c), "spool/inbox");
}

TEST(Config, CameraKeysLandInTheCameraOptions) {
  const Config v = parse_config(R"(
[source]
kind = "v4l2"
device = "/dev/video2"
format = "mjpeg"
width = 1280
height = 720
fps = 15
buffers = 6
timeout_ms = 2500
)",
                                "v.toml");
  EXPECT_EQ(v.source.kind, SourceKind::v4l2);
  EXPECT_EQ(v.source.v4l2.device, "/dev/video2");
  EXPECT_EQ(v.source.v4l2.format, "mjpeg");
  EXPECT_EQ(v.source.v4l2.width, 1280);
  EXPECT_EQ(v.source.v4l2.height, 720);
  EXPECT_EQ(v.source.v4l2.fps, 15);
  EXPECT_EQ(v.source.v4l2.buffers, 6);
  EXPECT_EQ(v.source.v4l2.timeout_ms, 2500);
  const Config l = parse_config(
      "[source]\nkind = \"libcamera\"\ncamera = \"/base/imx219\"\nwidth = 800\n", "l.toml");
  EXPECT_EQ(l.source.kind, SourceKind::libcamera);
  EXPECT_EQ(l.source.libcamera.camera, "/base/imx219");
  EXPECT_EQ(l.source.libcamera.width, 800);
  EXPECT_EQ(l.source.libcamera.height, 480);
  EXPECT_FALSE(same_source(v.source, l.source));
}

TEST(Config, WatchKeys) {
  const Config c =
      parse_config("[source]\ninbox = \"/srv/in\"\nafter = \"keep\"\nattempts = 5\n", "w");
  EXPECT_EQ(c.source.kind, SourceKind::watch);
  EXPECT_EQ(inbox_path(c), "/srv/in");
  EXPECT_TRUE(c.source.keep_inputs);
  EXPECT_EQ(c.source.attempts, 5);
}

struct BadCase {
  const char* toml;
  const char* message;  // expected in the error
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.message; }

class BadConfig : public testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, IsRefusedNamingTheKey) {
  try {
    parse_config(GetParam().toml, "cfg.toml");
    FAIL() << "accepted: " << GetParam().toml;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::config);
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("cfg.toml:", 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, BadConfig,
    testing::Values(BadCase{"[source]\nkind = \"usb\"\n", "source.kind"},
                    BadCase{"[source]\nfsp = 3\n", "source.fsp: unknown key"},
                    BadCase{"[source]\nkind = \"replay\"\n", "source.path"},
                    BadCase{"[source]\nfps = -1\n", "source.fps"},
                    BadCase{"[source]\nfps = \"fast\"\n", "source.fps"},
                    BadCase{"[source]\nloop = -2\n", "source.loop"},
                    BadCase{"[source]\nloop = 1.5\n", "source.loop"},
                    BadCase{"[source]\nmax_fps = -1\n", "source.max_fps"},
                    // Issue 11 (low): below ~1e-10 the frame period overflowed a duration cast.
                    BadCase{"[source]\nmax_fps = 1e-12\n", "source.max_fps"},
                    BadCase{"[source]\nkind = \"replay\"\npath = \"/x\"\nfps = 1e-9\n",
                            "source.fps"},
                    BadCase{"[pipeline]\nworkers = -1\n", "pipeline.workers"},
                    BadCase{"[pipeline]\nworkers = 65\n", "pipeline.workers"},
                    BadCase{"[source]\nafter = \"shred\"\n", "source.after"},
                    BadCase{"[source]\nattempts = 0\n", "source.attempts"},
                    BadCase{"[source]\nlive = 1\n", "source.live"},
                    BadCase{"[source]\nkind = \"v4l2\"\nfps = 29.97\n", "source.fps"},
                    BadCase{"[source]\nformat = \"h264\"\n", "source.format"},
                    BadCase{"[source]\nbuffers = 0\n", "source.buffers"},
                    BadCase{"[source]\nwidth = 0\n", "source.width"},
                    BadCase{"[pipeline]\ngrid_step = 0\n", "pipeline.grid_step"},
                    BadCase{"[pipeline]\ncanny_low = \"low\"\n", "pipeline.canny_low"},
                    BadCase{"[pipeline]\nmode = \"nope\"\n", "pipeline.mode"},
                    BadCase{"[pipeline]\nnot_a_param = 1\n", "pipeline.not_a_param: unknown key"},
                    BadCase{"[pipeline]\nmax_pixels = [1]\n", "pipeline.max_pixels"},
                    BadCase{"[output]\nformats = [\"om\", \"gltf\"]\n", "output.formats"},
                    BadCase{"[output]\nformats = []\n", "output.formats"},
                    BadCase{"[output]\nformats = [\"om\", \"om\"]\n", "output.formats"},
                    BadCase{"[output]\nformats = \"om\"\n", "output.formats"},
                    BadCase{"[output]\nkeep = -1\n", "output.keep"},
                    BadCase{"[output]\nspool = \"\"\n", "output.spool"},
                    BadCase{"[output]\nmetrics = \"\"\n", "output.metrics"},
                    BadCase{"[output]\nmetrics = \"/nonexistent/m.prom\"\n", "output.metrics"},
                    BadCase{"[output]\nsppol = \"/x\"\n", "output.sppol: unknown key"},
                    BadCase{"[sauce]\nkind = \"watch\"\n", "sauce: unknown table"},
                    BadCase{"source = 3\n", "source"},
                    BadCase{"[source]\nkind = \"watch\"\n\nfps = = 3\n", "cfg.toml:4"}));

// Issue 13: the preview and glTF are known names, nothing else is; the preview's size is WxH.
INSTANTIATE_TEST_SUITE_P(
    OutputFormats, BadConfig,
    testing::Values(
        BadCase{"[output]\nformats = [\"om\", \"jpg\"]\n", "cfg.toml:2: output.formats"},
        BadCase{"[output]\nformats = [\"PNG\"]\n", "cfg.toml:2: output.formats"},
        BadCase{"[output]\nformats = [\"png\", \"png\"]\n", "output.formats"},
        BadCase{"[output]\nformats = [\"ply\",\n  \"obj\",\n  \"png\"]\n",
                "cfg.toml:4: output.formats: \"obj\" and \"png\""},
        BadCase{"[output]\n\npreview_size = \"0x360\"\n", "cfg.toml:3: output.preview_size"},
        BadCase{"[output]\npreview_size = \"480x0\"\n", "cfg.toml:2: output.preview_size"},
        BadCase{"[output]\npreview_size = \"-480x360\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = \"480\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = \"480 x 360\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = \"480x360px\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = \"15x360\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = \"8193x360\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = \"480x100000\"\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = 480\n", "output.preview_size"},
        BadCase{"[output]\npreview_size = [480, 360]\n", "output.preview_size"}));

TEST(Config, ErrorsCarryTheLine) {
  try {
    parse_config("[source]\nkind = \"watch\"\nfps = -3\n", "cfg.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cfg.toml:3: source.fps", 0), 0u) << e.what();
  }
}

TEST(Config, MissingFileNamesIt) {
  try {
    load_config("/nonexistent/shadescan.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::config);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/shadescan.toml"), std::string::npos);
  }
}

}  // namespace
}  // namespace shadescan
