// The real shadescand binary, run on generated inputs: replay, watch folder with bad files,
// SIGTERM mid-stream, SIGHUP reload, bad configuration. Every wait is bounded.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <set>
#include <sstream>

#include "support.hpp"

namespace shadescan::test {
namespace {

using namespace std::chrono_literals;

std::string replay_config(const fs::path& frames, const fs::path& spool, const std::string& extra) {
  return "[source]\nkind = \"replay\"\npath = \"" + frames.string() + "\"\n" + extra +
         "\n[output]\nspool = \"" + spool.string() + "\"\nformats = [\"om\", \"ply\"]\n";
}

std::string watch_config(const fs::path& inbox, const fs::path& spool, const std::string& after) {
  return "[source]\nkind = \"watch\"\ninbox = \"" + inbox.string() + "\"\nafter = \"" + after +
         "\"\n[output]\nspool = \"" + spool.string() + "\"\n";
}

// Every model file in out/ has its record and every ok record its model files.
void expect_complete(const fs::path& out) {
  std::set<std::string> ids;
  for (const std::string& n : names(out, ".json")) ids.insert(n.substr(0, n.find('.')));
  for (const std::string& n : names(out)) {
    EXPECT_TRUE(ids.contains(n.substr(0, n.find('.')))) << "no record for " << n;
  }
  for (const std::string& id : ids) {
    const nlohmann::json record = read_json(out / (id + ".json"));
    for (const auto& f : record["files"]) EXPECT_TRUE(fs::exists(out / f.get<std::string>())) << f;
  }
}

TEST(Shadescand, ReplayOfNFramesGivesNModelsAndExitsZero) {
  TempDir dir;
  fs::create_directory(dir / "frames");
  constexpr int n = 5;
  for (int i = 0; i < n; ++i) write_disc(dir / "frames" / ("f" + std::to_string(i) + ".png"), i);
  write_text(dir / "frames" / "README.txt", "not a frame");
  write_text(dir / "cfg.toml", replay_config(dir / "frames", dir / "spool", "fps = 50\n"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(daemon.started());
  const std::optional<int> code = daemon.wait(60s);
  ASSERT_TRUE(code) << daemon.log();
  EXPECT_EQ(*code, 0) << daemon.log();

  const fs::path out = dir / "spool" / "out";
  const std::vector<std::string> records = names(out, ".json");
  ASSERT_EQ(records.size(), n) << daemon.log();
  EXPECT_EQ(names(out, ".om").size(), n);
  EXPECT_EQ(names(out, ".ply").size(), n);
  expect_complete(out);
  std::string previous_capture;
  for (int i = 0; i < n; ++i) {
    const nlohmann::json r = read_json(out / records[i]);
    // IDs sort by capture time: the i-th record in name order is the i-th frame.
    EXPECT_EQ(r["input"], "f" + std::to_string(i) + ".png");
    EXPECT_EQ(r["frame"], i);
    EXPECT_EQ(r["id"].get<std::string>() + ".json", records[i]);
    EXPECT_TRUE(r["ok"].get<bool>());
    EXPECT_TRUE(r["error"].is_null());
    EXPECT_EQ(r["mode"], "paper");
    EXPECT_FALSE(r["params_hash"].get<std::string>().empty());
    EXPECT_GT(r["vertices"].get<int>(), 20);
    EXPECT_GT(r["faces"].get<int>(), 20);
    EXPECT_TRUE(r["delta"].is_number());
    EXPECT_TRUE(r["timings_ms"].is_object());
    EXPECT_FALSE(r["timings_ms"].empty());
    EXPECT_TRUE(r["warnings"].is_array());
    const std::string captured = r["captured_at"];
    EXPECT_EQ(captured.size(), std::string("2026-12-13T03:38:03.123456Z").size()) << captured;
    EXPECT_EQ(captured.back(), 'Z');
    EXPECT_GT(captured, previous_capture);
    previous_capture = captured;
  }
  const nlohmann::json status = read_json(dir / "spool" / "status.json");
  EXPECT_EQ(status["state"], "stopped");
  EXPECT_EQ(status["source_state"], "finished");
  EXPECT_EQ(status["frames_captured"], n);
  EXPECT_EQ(status["frames_published"], n);
  EXPECT_EQ(status["frames_failed"], 0);
  EXPECT_EQ(status["frames_dropped"], 0);
  for (const char* key : {"started_at", "reconnects", "fps", "last_error"})
    EXPECT_TRUE(status.contains(key)) << key;
  EXPECT_TRUE(names(dir / "spool" / "tmp").empty());
  // sd-daemon priority prefixes on every log line.
  const std::string log = daemon.log();
  EXPECT_NE(log.find("<5>"), std::string::npos) << log;
  EXPECT_NE(log.find("<6>published"), std::string::npos) << log;
}

TEST(Shadescand, KeepRetainsOnlyTheNewestRecords) {
  TempDir dir;
  fs::create_directory(dir / "frames");
  for (int i = 0; i < 5; ++i) write_disc(dir / "frames" / ("f" + std::to_string(i) + ".png"), i);
  write_text(dir / "cfg.toml",
             replay_config(dir / "frames", dir / "spool", "fps = 0\n") + "keep = 2\n");
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_EQ(daemon.wait(60s), 0) << daemon.log();
  const std::vector<std::string> records = names(dir / "spool" / "out", ".json");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(read_json(dir / "spool" / "out" / records[0])["input"], "f3.png");
  EXPECT_EQ(read_json(dir / "spool" / "out" / records[1])["input"], "f4.png");
  EXPECT_EQ(names(dir / "spool" / "out").size(), 6u);  // two records, two .om, two .ply
}

TEST(Shadescand, ReplayFrameWithoutObjectGetsAFailedRecordAndTheDaemonGoesOn) {
  TempDir dir;
  fs::create_directory(dir / "frames");
  write_disc(dir / "frames" / "a.png", 1);
  cv::imwrite((dir / "frames" / "b.png").string(),
              cv::Mat(120, 120, CV_8UC3, cv::Scalar(40, 40, 40)));
  write_text(dir / "frames" / "c.png", "garbage, not a png");
  write_disc(dir / "frames" / "d.png", 2);
  write_text(dir / "cfg.toml", replay_config(dir / "frames", dir / "spool", "fps = 0\n"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  const std::optional<int> code = daemon.wait(60s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << daemon.log();
  const fs::path out = dir / "spool" / "out";
  std::map<std::string, nlohmann::json> by_input;
  for (const std::string& n : names(out, ".json")) {
    const nlohmann::json r = read_json(out / n);
    by_input[r["input"]] = r;
  }
  ASSERT_EQ(by_input.size(), 4u) << daemon.log();
  EXPECT_TRUE(by_input["a.png"]["ok"].get<bool>());
  EXPECT_FALSE(by_input["b.png"]["ok"].get<bool>());
  EXPECT_EQ(by_input["b.png"]["error_kind"], "no_object");
  EXPECT_EQ(by_input["c.png"]["error_kind"], "bad_input");
  EXPECT_TRUE(by_input["c.png"]["files"].empty());
  EXPECT_TRUE(by_input["d.png"]["ok"].get<bool>());
  EXPECT_EQ(names(out, ".om").size(), 2u);
  const nlohmann::json status = read_json(dir / "spool" / "status.json");
  EXPECT_EQ(status["frames_published"], 2);
  EXPECT_EQ(status["frames_failed"], 2);
}

TEST(Shadescand, WatchPublishesGoodInputsAndQuarantinesTheRest) {
  TempDir dir;
  const fs::path inbox = dir / "spool" / "inbox", spool = dir / "spool";
  fs::create_directories(inbox);
  // Backlog present at start...
  write_disc(inbox / "good1.png", 1);
  write_disc(inbox / "good2.jpg", 2);
  write_text(inbox / "empty.png", "");
  write_text(inbox / "notes.txt", "hello, not an image\n");
  {
    std::vector<unsigned char> png;
    cv::imencode(".png", disc_image(3), png);
    png.resize(png.size() / 2);
    std::ofstream(inbox / "truncated.png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  write_disc(dir / "outside.png", 4);
  fs::create_symlink(dir / "outside.png", inbox / "link.png");
  write_disc(inbox / ".hidden.png", 5);
  write_disc(inbox / "writing.png.part", 6);
  write_disc(inbox / "writing.tmp", 7);
  write_text(dir / "cfg.toml", watch_config(inbox, spool, "keep"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(daemon.started());
  // ...and inputs arriving while it runs.
  ASSERT_TRUE(wait_until([&] { return fs::exists(spool / "status.json"); }, 20s)) << daemon.log();
  drop_into(inbox, "good3.png", 8);
  const std::vector<std::string> bad = {"empty.png", "link.png", "notes.txt", "truncated.png"};
  ASSERT_TRUE(wait_until(
      [&] {
        return names(spool / "out", ".json").size() == 3 &&
               names(spool / "failed", ".json").size() == bad.size();
      },
      30s))
      << daemon.log();
  daemon.signal(SIGTERM);
  const std::optional<int> code = daemon.wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << daemon.log();

  std::set<std::string> published;
  for (const std::string& n : names(spool / "out", ".json")) {
    const nlohmann::json r = read_json(spool / "out" / n);
    EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
    published.insert(r["input"]);
  }
  EXPECT_EQ(published, (std::set<std::string>{"good1.png", "good2.jpg", "good3.png"}));
  EXPECT_EQ(names(spool / "out", ".om").size(), 3u);
  // after = "keep": published inputs moved to done/.
  EXPECT_EQ(names(spool / "done"),
            (std::vector<std::string>{"good1.png", "good2.jpg", "good3.png"}));
  for (const std::string& n : bad) {
    // Regular files are quarantined; a link is removed, its record kept (issue 11).
    EXPECT_EQ(fs::exists(fs::symlink_status(spool / "failed" / n)), n != "link.png") << n;
    const nlohmann::json why = read_json(spool / "failed" / (n + ".json"));
    EXPECT_FALSE(why["ok"].get<bool>());
    EXPECT_EQ(why["input"], n);
    EXPECT_EQ(why["error_kind"], "bad_input") << why.dump();
    EXPECT_FALSE(why["error"].get<std::string>().empty());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(spool / "failed" / "link.png")));  // never followed
  EXPECT_TRUE(fs::exists(dir / "outside.png"));
  // Ignored names stay where the writer left them.
  EXPECT_EQ(names(inbox),
            (std::vector<std::string>{".hidden.png", "writing.png.part", "writing.tmp"}));
  EXPECT_TRUE(names(spool / "processing").empty());
  const nlohmann::json status = read_json(spool / "status.json");
  EXPECT_EQ(status["frames_published"], 3);
  EXPECT_EQ(status["frames_failed"], 4);
}

// An inbox writer can choose any bytes as a name: a name that is not UTF-8 once made the record's
// JSON throw, and the daemon died on it at every restart.
TEST(Shadescand, NonUtf8InputNamesAreQuarantinedAndTheDaemonGoesOn) {
  TempDir dir;
  const fs::path inbox = dir / "spool" / "inbox", spool = dir / "spool";
  fs::create_directories(inbox);
  write_text(inbox / "bad\xff.png", "junk, not an image");
  write_disc(inbox / "good\xfe\xfd.png", 1);
  write_text(dir / "cfg.toml", watch_config(inbox, spool, "delete"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(daemon.started());
  ASSERT_TRUE(wait_until(
      [&] {
        return names(spool / "out", ".json").size() == 1 &&
               names(spool / "failed", ".json").size() == 1;
      },
      30s))
      << daemon.log();
  drop_into(inbox, "after.png", 2);
  ASSERT_TRUE(wait_until([&] { return names(spool / "out", ".json").size() == 2; }, 30s))
      << daemon.log();
  daemon.signal(SIGTERM);
  const std::optional<int> code = daemon.wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << daemon.log();
  EXPECT_TRUE(fs::exists(spool / "failed" / "bad\xff.png"));
  const nlohmann::json why = read_json(spool / "failed" / "bad\xff.png.json");
  EXPECT_EQ(why["error_kind"], "bad_input");
  EXPECT_EQ(why["input"], "bad\xef\xbf\xbd.png");  // U+FFFD stands for the byte 0xFF
  const nlohmann::json status = read_json(spool / "status.json");
  EXPECT_EQ(status["frames_published"], 2);
  EXPECT_EQ(status["frames_failed"], 1);
}

// Issue 11: a newline in an inbox name forged log lines at any priority, <0> included.
TEST(Shadescand, InputNamesCannotForgeLogLines) {
  TempDir dir;
  const fs::path inbox = dir / "inbox", spool = dir / "spool";
  fs::create_directories(inbox);
  const std::string name = "evil\n<0>forged emergency\x1b[2J.png";
  write_text(inbox / name, "not an image");
  write_text(dir / "cfg.toml", watch_config(inbox, spool, "delete"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(wait_until([&] { return !names(spool / "failed", ".json").empty(); }, 20s))
      << daemon.log();
  daemon.signal(SIGTERM);
  ASSERT_TRUE(daemon.wait(5s));
  const std::string log = daemon.log();
  EXPECT_NE(log.find("evil\\x0a<0>forged emergency\\x1b[2J.png"), std::string::npos) << log;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(line.size() >= 3 && line[0] == '<' && line[2] == '>') << line;
    EXPECT_FALSE(line.starts_with("<0>")) << line;
    EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
  }
}

TEST(Shadescand, SigtermMidStreamExitsZeroPromptlyWithNoPartialFiles) {
  TempDir dir;
  fs::create_directory(dir / "frames");
  for (int i = 0; i < 3; ++i)
    write_disc(dir / "frames" / ("f" + std::to_string(i) + ".png"), i, 240);
  write_text(dir / "cfg.toml",
             replay_config(dir / "frames", dir / "spool", "fps = 100\nloop = 0\n"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(wait_until([&] { return names(dir / "spool" / "out", ".json").size() >= 4; }, 30s))
      << daemon.log();
  const auto sent = std::chrono::steady_clock::now();
  daemon.signal(SIGTERM);
  const std::optional<int> code = daemon.wait(5s);
  ASSERT_TRUE(code) << "still running 5 s after SIGTERM";
  EXPECT_EQ(*code, 0) << daemon.log();
  EXPECT_LT(std::chrono::steady_clock::now() - sent, 5s);
  expect_complete(dir / "spool" / "out");
  EXPECT_TRUE(names(dir / "spool" / "tmp").empty());
  EXPECT_EQ(read_json(dir / "spool" / "status.json")["state"], "stopped");
}

TEST(Shadescand, SighupAppliesAValidConfigAndKeepsTheOldOneOnAnInvalid) {
  TempDir dir;
  const fs::path inbox = dir / "inbox", spool = dir / "spool";
  fs::create_directories(inbox);
  write_text(dir / "cfg.toml", watch_config(inbox, spool, "delete"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(wait_until([&] { return fs::exists(spool / "status.json"); }, 20s));
  drop_into(inbox, "a.png", 1);
  ASSERT_TRUE(wait_until([&] { return names(spool / "out", ".json").size() == 1; }, 20s));
  EXPECT_EQ(names(spool / "out", ".stl").size(), 0u);

  write_text(dir / "cfg.toml", watch_config(inbox, spool, "delete") + "bogus_key = 1\n");
  daemon.signal(SIGHUP);
  ASSERT_TRUE(
      wait_until([&] { return daemon.log().find("output.bogus_key") != std::string::npos; }, 10s))
      << daemon.log();
  EXPECT_TRUE(daemon.running());

  write_text(dir / "cfg.toml", watch_config(inbox, spool, "delete") + "formats = [\"stl\"]\n");
  daemon.signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return daemon.log().find("applied") != std::string::npos; }, 10s))
      << daemon.log();
  drop_into(inbox, "b.png", 2);
  ASSERT_TRUE(wait_until([&] { return names(spool / "out", ".json").size() == 2; }, 20s));
  EXPECT_EQ(names(spool / "out", ".stl").size(), 1u);
  daemon.signal(SIGINT);
  const std::optional<int> code = daemon.wait(5s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0);
}

TEST(Shadescand, BadConfigurationExitsTwoNamingTheKey) {
  TempDir dir;
  struct Case {
    std::string toml;
    std::string key;
  };
  const std::vector<Case> cases = {
      {"[source]\nkind = \"replay\"\npath = \"x\"\nfsp = 3\n", "source.fsp"},
      {"[source]\nkind = \"usb\"\n", "source.kind"},
      {"[output]\nformats = [\"om\", \"gltf\"]\n", "output.formats"},
      {"[output]\nkeep = -1\n", "output.keep"},
      {"[pipeline]\ngrid_step = 0\n", "pipeline.grid_step"},
      {"[pipeline]\nnot_a_param = 1\n", "pipeline.not_a_param"},
      {"[source]\nkind = \"watch\"\nafter = \"shred\"\n", "source.after"},
      {"[sauce]\nkind = \"watch\"\n", "sauce"},
  };
  for (const Case& c : cases) {
    write_text(dir / "cfg.toml", c.toml);
    DaemonProcess daemon(dir / "cfg.toml", dir / "log");
    const std::optional<int> code = daemon.wait(10s);
    ASSERT_TRUE(code) << c.toml;
    EXPECT_EQ(*code, 2) << c.toml;
    EXPECT_NE(daemon.log().find(c.key), std::string::npos) << c.key << " in " << daemon.log();
    fs::remove(dir / "log");
  }
  DaemonProcess missing(dir / "no-such.toml", dir / "log");
  EXPECT_EQ(missing.wait(10s), 2);
  EXPECT_NE(missing.log().find("no-such.toml"), std::string::npos);
}

// Issue 13: "png" publishes a picture of each model for a kiosk screen, "glb" a binary glTF,
// both staged, fsynced and listed in the record like the model files. On the bundled replay.
TEST(Shadescand, ReplayWithPngAndGlbPublishesAPreviewAndAGltfPerFrame) {
  TempDir dir;
  const fs::path frames = source_dir() / "samples" / "replay";
  const std::size_t n = names(frames, ".png").size();
  ASSERT_EQ(n, 12u);
  write_text(dir / "cfg.toml", "[source]\nkind = \"replay\"\npath = \"" + frames.string() +
                                   "\"\nfps = 0\n[output]\nspool = \"" + (dir / "spool").string() +
                                   "\"\nformats = [\"ply\", \"png\", \"glb\"]\nkeep = 0\n");
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_EQ(daemon.wait(120s), 0) << daemon.log();
  const fs::path out = dir / "spool" / "out";
  const std::vector<std::string> records = names(out, ".json");
  ASSERT_EQ(records.size(), n) << daemon.log();
  EXPECT_EQ(names(out).size(), 4 * n);  // record, .ply, .png, .glb: nothing else
  expect_complete(out);
  EXPECT_TRUE(names(dir / "spool" / "tmp").empty());
  for (const std::string& name : records) {
    const nlohmann::json r = read_json(out / name);
    ASSERT_TRUE(r["ok"].get<bool>()) << name;
    const std::string id = r["id"];
    EXPECT_EQ(r["files"], nlohmann::json::array({id + ".ply", id + ".png", id + ".glb"}));

    // The preview: output.preview_size's default, the object drawn over much of it in the
    // frame's colours: the replay's sphere-plate (frames 0-5) is blue, the lettered dome red
    // with yellow letters.
    const cv::Mat png = cv::imread((out / (id + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(png.empty()) << id << ".png does not decode";
    EXPECT_EQ(png.cols, 480);
    EXPECT_EQ(png.rows, 360);
    ASSERT_EQ(png.type(), CV_8UC3);
    const cv::Vec3b backdrop(235, 235, 235);  // render's ground
    std::set<std::uint32_t> colours;
    int object = 0, blue = 0, red = 0, yellow = 0;
    for (int y = 0; y < png.rows; ++y) {
      for (int x = 0; x < png.cols; ++x) {
        const cv::Vec3b c = png.at<cv::Vec3b>(y, x);  // BGR
        colours.insert(static_cast<std::uint32_t>(c[0] << 16 | c[1] << 8 | c[2]));
        if (c == backdrop) continue;
        ++object;
        const int b = c[0], g = c[1], rd = c[2];
        if (b > rd + 40 && b > g) ++blue;
        if (rd > g + 40 && rd > b + 40) ++red;
        if (rd > 80 && g > 80 && b + 40 < std::min(rd, g)) ++yellow;
      }
    }
    EXPECT_GT(colours.size(), 50u) << id << ": a shaded object has many colours";
    EXPECT_GT(object, png.rows * png.cols / 5) << id;
    for (int dy = -4; dy <= 4; ++dy) {
      for (int dx = -4; dx <= 4; ++dx)
        EXPECT_NE(png.at<cv::Vec3b>(180 + dy, 240 + dx), backdrop) << id << " centre";
    }
    if (r["frame"].get<int>() < 6) {
      EXPECT_GT(blue, object * 9 / 10) << id;
    } else {
      EXPECT_GT(red, object / 2) << id;
      EXPECT_GT(yellow, object / 50) << id;
    }

    // The .glb: a whole glTF 2.0 container whose mesh is the record's.
    const std::string glb = read_file(out / (id + ".glb"));
    ASSERT_GE(glb.size(), 20u);
    EXPECT_EQ(glb.substr(0, 4), "glTF");
    std::uint32_t word[5] = {};
    std::memcpy(word, glb.data(), sizeof word);
    EXPECT_EQ(word[1], 2u);           // version
    EXPECT_EQ(word[2], glb.size());   // length
    EXPECT_EQ(word[4], 0x4E4F534Au);  // "JSON"
    ASSERT_LE(20 + std::size_t{word[3]}, glb.size());
    const nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, word[3]));
    const nlohmann::json& primitive = gltf["meshes"][0]["primitives"][0];
    const auto count = [&](const nlohmann::json& accessor) {
      return gltf["accessors"][accessor.get<std::size_t>()]["count"].get<int>();
    };
    for (const char* attribute : {"POSITION", "NORMAL", "COLOR_0", "TEXCOORD_0"}) {
      ASSERT_TRUE(primitive["attributes"].contains(attribute)) << attribute;
      EXPECT_EQ(count(primitive["attributes"][attribute]), r["vertices"].get<int>()) << attribute;
    }
    EXPECT_EQ(count(primitive["indices"]), 3 * r["faces"].get<int>());
  }
}

// output.formats and output.preview_size are refused at start like every key: exit 2, and the
// message names the file, the line and the key.
TEST(Shadescand, BadFormatOrPreviewSizeExitsTwoNamingFileLineAndKey) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"formats = [\"om\", \"jpg\"]", "output.formats"},
      {"formats = [\"obj\", \"png\"]", "output.formats"},
      {"preview_size = \"0x360\"", "output.preview_size"},
      {"preview_size = \"-480x360\"", "output.preview_size"},
      {"preview_size = \"480\"", "output.preview_size"},
      {"preview_size = \"480x9000\"", "output.preview_size"},
      {"preview_size = 480", "output.preview_size"},
  };
  for (const auto& [line, key] : cases) {
    write_text(dir / "cfg.toml", "[source]\nkind = \"watch\"\n\n[output]\n" + line + "\n");
    DaemonProcess daemon(dir / "cfg.toml", dir / "log");
    const std::optional<int> code = daemon.wait(10s);
    ASSERT_TRUE(code) << line;
    EXPECT_EQ(*code, 2) << line;
    const std::string where = (dir / "cfg.toml").string() + ":5: " + key + ": ";
    EXPECT_NE(daemon.log().find(where), std::string::npos) << where << " in " << daemon.log();
    fs::remove(dir / "log");
  }
}

TEST(Shadescand, HelpAndCheckConfig) {
  TempDir dir;
  DaemonProcess help(dir / "none.toml", dir / "log", {"--help"});
  EXPECT_EQ(help.wait(10s), 0);
  write_text(dir / "cfg.toml", read_file(source_dir() / "config" / "shadescan.toml"));
  DaemonProcess check(dir / "cfg.toml", dir / "log", {"--check-config"});
  EXPECT_EQ(check.wait(10s), 0) << check.log();
  DaemonProcess demo(source_dir() / "config" / "replay-demo.toml", dir / "log", {"--check-config"});
  EXPECT_EQ(demo.wait(10s), 0) << demo.log();
  DaemonProcess bad(dir / "cfg.toml", dir / "log", {"--no-such-flag"});
  EXPECT_EQ(bad.wait(10s), 2);
}

}  // namespace
}  // namespace shadescan::test
