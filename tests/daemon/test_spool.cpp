// The spool protocol in-process: publish order and content, replace, retention, clean start.
#include <gtest/gtest.h>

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

TEST(Spool, RetainRemovesTheOldestRecordsAndTheirFiles) {
  TempDir dir;
  Spool spool(dir / "spool");
  const Model model = disc_model();
  for (const char* id : {"20260103-c", "20260101-a", "20260102-b"})
    spool.publish(result(id, &model), {"om"}, {});
  spool.retain(0);  // unlimited
  EXPECT_EQ(spool.records(), 3u);
  spool.retain(2);
  EXPECT_EQ(names(spool.out()), (std::vector<std::string>{"20260102-b.json", "20260102-b.om",
                                                          "20260103-c.json", "20260103-c.om"}));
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
