// The spool protocol in-process: publish order and content, replace, retention, clean start.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <limits>

#include "base/error.hpp"
#include "daemon/spool.hpp"
#include "io/model.hpp"
#include "pipeline/reconstruct.hpp"
#include "support.hpp"

namespace shadescan {
namespace {

using test::names;
using test::TempDir;

Model disc_model() { return build_model(reconstruct(test::disc_image(1), Params{})); }

// A published frame's result: `id`, with a model when one is given, `input` naming it.
FrameResult result(const std::string& id, const Model* model, const std::string& input = "x") {
  FrameResult r;
  r.id = id;
  r.input = input;
  if (model) {
    r.model = std::make_unique<Model>(*model);
  } else {
    r.error_kind = ErrorKind::no_object;
    r.error = "why";
  }
  return r;
}

TEST(Spool, CreatesItsFoldersAndCleansTmpAndOrphansAtStart) {
  TempDir dir;
  const std::filesystem::path root = dir / "spool";
  std::filesystem::create_directories(root / "tmp" / "half-published");
  std::filesystem::create_directories(root / "out");
  test::write_text(root / "out" / "orphan-1.om", "model without record");
  test::write_text(root / "out" / "kept-1.om", "model");
  test::write_text(root / "out" / "kept-1.json", "{}");
  const Spool spool(root);
  for (const char* d : {"out", "tmp", "failed", "processing", "done"})
    EXPECT_TRUE(std::filesystem::is_directory(root / d)) << d;
  EXPECT_TRUE(names(root / "tmp").empty());
  EXPECT_EQ(names(root / "out"), (std::vector<std::string>{"kept-1.json", "kept-1.om"}));
  EXPECT_EQ(spool.records(), 1u);
}

TEST(Spool, PublishWritesEveryFormatThenTheRecordNamingThem) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  spool.publish(result("20260101T000000_000001-a", &model), {"om", "ply", "stl"},
                test::disc_image(1));
  const auto out = names(spool.out());
  EXPECT_EQ(out, (std::vector<std::string>{
                     "20260101T000000_000001-a.json", "20260101T000000_000001-a.om",
                     "20260101T000000_000001-a.ply", "20260101T000000_000001-a.stl"}));
  const nlohmann::json record = test::read_json(spool.out() / "20260101T000000_000001-a.json");
  EXPECT_EQ(record["files"].size(), 3u);
  EXPECT_EQ(record["ok"], true);
  EXPECT_TRUE(names(spool.tmp()).empty());
  EXPECT_GT(std::filesystem::file_size(spool.out() / "20260101T000000_000001-a.om"), 1000u);
}

// Issue 13: "png" is <id>.png, the model drawn from three-quarters at the preview size, and
// "glb" a binary glTF; both are listed in the record like the model files.
TEST(Spool, PublishWritesThePreviewAndTheGlbListedInTheRecord) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  spool.publish(result("20260101T000000_000001-a", &model), {"png", "glb"}, test::disc_image(1),
                {200, 150});
  EXPECT_EQ(names(spool.out()), (std::vector<std::string>{"20260101T000000_000001-a.glb",
                                                          "20260101T000000_000001-a.json",
                                                          "20260101T000000_000001-a.png"}));
  const nlohmann::json record = test::read_json(spool.out() / "20260101T000000_000001-a.json");
  EXPECT_EQ(record["files"], nlohmann::json::array(
                                 {"20260101T000000_000001-a.png", "20260101T000000_000001-a.glb"}));
  const cv::Mat png = cv::imread((spool.out() / "20260101T000000_000001-a.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.size(), cv::Size(200, 150));
  cv::Mat grey;
  cv::cvtColor(png, grey, cv::COLOR_BGR2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_GT(hi - lo, 50) << "the preview shows the disc, not a blank picture";
  EXPECT_EQ(test::read_file(spool.out() / "20260101T000000_000001-a.glb").substr(0, 4), "glTF");
  EXPECT_TRUE(names(spool.tmp()).empty());
}

TEST(Spool, RetentionRemovesPreviewsAndGlbsWithTheirRecords) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  for (const char* id : {"20260101-a", "20260102-b", "20260103-c"})
    spool.publish(result(id, &model), {"ply", "png", "glb"}, {});
  spool.retain(1);
  EXPECT_EQ(names(spool.out()), (std::vector<std::string>{"20260103-c.glb", "20260103-c.json",
                                                          "20260103-c.ply", "20260103-c.png"}));
  // A restart finds the same: every file of the record kept, and none of the others.
  const Spool again(dir / "spool");
  EXPECT_EQ(again.records(), 1u);
  EXPECT_EQ(names(again.out()).size(), 4u);
}

// The obj's texture and the preview are both <id>.png: the configuration refuses the pair, and
// so does the spool, before it writes anything.
TEST(Spool, ObjWithPngIsRefusedAndNothingIsWritten) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  try {
    spool.publish(result("id-1", &model), {"obj", "png"}, test::disc_image(1));
    ADD_FAILURE() << "obj with png was published";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
  }
  EXPECT_TRUE(names(spool.out()).empty());
  EXPECT_TRUE(names(spool.tmp()).empty());
}

// A model the writers refuse is the frame's failure, not the disk's: staged as a record of kind
// internal (and nothing else), where the daemon used to retry it every second for good, holding
// back every frame behind it.
TEST(Spool, AModelTheWritersRefuseIsStagedAsAFailureRecord) {
  TempDir dir;
  Spool spool(dir / "spool");
  Model model = disc_model();
  model.set_point(model.vertex_handle(0),
                  Model::Point(std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f));
  for (const std::vector<std::string>& formats :
       {std::vector<std::string>{"om", "glb"}, std::vector<std::string>{"png"}}) {
    const std::string id = "id-" + formats.back();
    FrameResult r = result(id, &model);
    try {
      (void)spool.stage(r, formats, test::disc_image(1));
      ADD_FAILURE() << formats.back() << ": a model with a NaN vertex was staged";
    } catch (const Error& e) {
      EXPECT_NE(e.kind(), ErrorKind::io) << e.what();
    }
    spool.commit(stage_frame(spool, r, formats, test::disc_image(1)));
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.error_kind, ErrorKind::internal);
    const nlohmann::json record = test::read_json(spool.out() / (id + ".json"));
    EXPECT_EQ(record["ok"], false);
    EXPECT_EQ(record["error_kind"], "internal");
    EXPECT_NE(record["error"].get<std::string>().find("not a finite point"), std::string::npos)
        << record["error"];
    EXPECT_TRUE(record["files"].empty());
  }
  EXPECT_EQ(names(spool.out()), (std::vector<std::string>{"id-glb.json", "id-png.json"}));
  EXPECT_TRUE(names(spool.tmp()).empty());
}

TEST(Spool, PublishingAnIdAgainReplacesIt) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  spool.publish(result("id-1", &model, "first"), {"om"}, {});
  spool.publish(result("id-1", &model, "second"), {"om"}, {});
  EXPECT_EQ(names(spool.out()), (std::vector<std::string>{"id-1.json", "id-1.om"}));
  EXPECT_EQ(test::read_json(spool.out() / "id-1.json")["input"], "second");
  EXPECT_EQ(spool.records(), 1u);
}

TEST(Spool, FailureRecordHasNoModelFiles) {
  TempDir dir;
  Spool spool(dir / "spool");
  spool.publish(result("id-1", nullptr), {"om"}, {});
  EXPECT_EQ(names(spool.out()), std::vector<std::string>{"id-1.json"});
  EXPECT_TRUE(test::read_json(spool.out() / "id-1.json")["files"].empty());
  spool.write_failure("bad.png", result("id-2", nullptr, "bad.png"));
  EXPECT_EQ(test::read_json(spool.failed() / "bad.png.json")["error"], "why");
  const std::string longest(255, 'n');  // NAME_MAX: no room left for ".json"
  spool.write_failure(longest, result("id-3", nullptr, longest));
  EXPECT_EQ(test::read_json(spool.failed() / (longest.substr(0, 240) + ".json"))["input"], longest);
}

// Issue 11: retention went by the ID, i.e. by the input's mtime, which its writer sets: an input
// dated in the past was deleted at once, one dated in the future never. By publish order now.
TEST(Spool, RetainRemovesTheRecordsPublishedFirstAndTheirFiles) {
  TempDir dir;
  const Model model = disc_model();
  {
    Spool spool(dir / "spool");
    for (const char* id : {"20260103-c", "20260101-a", "20260102-b"})
      spool.publish(result(id, &model), {"om"}, {});
    spool.retain(0);  // unlimited
    EXPECT_EQ(spool.records(), 3u);
    spool.retain(2);
    EXPECT_EQ(names(spool.out()), (std::vector<std::string>{"20260101-a.json", "20260101-a.om",
                                                            "20260102-b.json", "20260102-b.om"}));
    spool.publish(result("20260101-a", &model), {"om"}, {});  // again: now the newest
  }
  // A restart orders the records it finds by when they were written.
  Spool spool(dir / "spool");
  spool.publish(result("19990101-old", &model), {"om"}, {});
  spool.retain(2);
  EXPECT_EQ(names(spool.out(), ".json"),
            (std::vector<std::string>{"19990101-old.json", "20260101-a.json"}));
}

// Issue 11: quarantine overwrote on name collisions; nothing in failed/ is replaced now.
TEST(Spool, FailureRecordsNeverReplaceEachOther) {
  TempDir dir;
  Spool spool(dir / "spool");
  EXPECT_EQ(spool.write_failure("a", result("id-1", nullptr, "a")), "a");
  test::write_text(spool.failed() / "a", "the input");  // as the watch source moves it
  // An input named like the first one's record, then the same name again.
  EXPECT_EQ(spool.write_failure("a.json", result("id-2", nullptr, "a.json")), "a.json~1");
  EXPECT_EQ(spool.write_failure("a", result("id-3", nullptr, "a")), "a~1");
  const std::string long_a = std::string(250, 'x') + "a", long_b = std::string(250, 'x') + "b";
  const std::string first = spool.write_failure(long_a, result("id-4", nullptr, long_a));
  const std::string second = spool.write_failure(long_b, result("id-5", nullptr, long_b));
  EXPECT_NE(first, second);
  EXPECT_LE(second.size() + 5, 255u);
  EXPECT_EQ(test::read_json(spool.failed() / "a.json")["input"], "a");
  EXPECT_EQ(test::read_json(spool.failed() / "a.json~1.json")["input"], "a.json");
  EXPECT_EQ(test::read_json(spool.failed() / "a~1.json")["quarantined_as"], "a~1");
  EXPECT_EQ(test::read_json(spool.failed() / (second + ".json"))["input"], long_b);
  EXPECT_EQ(names(spool.failed()).size(), 6u);
}

// Root writes through permissions, so for root the folder is made immutable (chattr +i).
bool set_unwritable(const std::filesystem::path& dir, bool on) {
  if (::geteuid() != 0) {
    std::filesystem::permissions(
        dir, on ? std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec
                : std::filesystem::perms::owner_all);
    return true;
  }
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return false;
  int flags = 0;
  bool ok = ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
  flags = on ? flags | FS_IMMUTABLE_FL : flags & ~FS_IMMUTABLE_FL;
  ok = ok && ::ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
  ::close(fd);
  return ok;
}

// Issue 11 (low): a spool that cannot be written signalled READY and claimed nothing.
TEST(Spool, UnwritableSpoolRefusedAtStart) {
  TempDir dir;
  { Spool spool(dir / "spool"); }
  if (!set_unwritable(dir / "spool" / "tmp", true)) GTEST_SKIP() << "no chattr +i here";
  std::string msg;
  try {
    Spool spool(dir / "spool");
  } catch (const Error& e) {
    msg = e.what();
  }
  set_unwritable(dir / "spool" / "tmp", false);
  EXPECT_NE(msg.find("tmp"), std::string::npos) << msg;
}

TEST(Spool, UnwritableFormatLeavesNothingBehind) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  EXPECT_THROW(spool.publish(result("id-1", &model), {"om", "no-such-format"}, {}), Error);
  EXPECT_TRUE(names(spool.out()).empty());
  EXPECT_TRUE(names(spool.tmp()).empty());
}

TEST(Spool, StatusIsReplacedWhole) {
  TempDir dir;
  Spool spool(dir / "spool");
  spool.write_status({{"state", "running"}});
  spool.write_status({{"state", "stopped"}});
  EXPECT_EQ(test::read_json(spool.root() / "status.json")["state"], "stopped");
  EXPECT_TRUE(names(spool.tmp()).empty());
}

}  // namespace
}  // namespace shadescan
