// Small parts of the daemon: IDs and timestamps, frame results and their records, status.
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/frame_id.hpp"
#include "daemon/frame_result.hpp"
#include "daemon/record.hpp"
#include "daemon/status.hpp"
#include "support.hpp"

namespace shadescan {
namespace {

using namespace std::chrono_literals;

std::chrono::system_clock::time_point at(long long micros) {
  return std::chrono::system_clock::time_point(std::chrono::microseconds(micros));
}

TEST(FrameId, SortsByCaptureTimeAndCarriesTheContentKey) {
  Frame a, b;
  a.captured_at = at(1'765'000'000'000'001);
  b.captured_at = at(1'765'000'000'900'000);
  a.content_key = "ffffffffffffffff";
  b.content_key = "0000000000000000";
  EXPECT_LT(frame_id(a), frame_id(b));
  EXPECT_EQ(frame_id(a), "20251206T054640_000001-ffffffffffffffff");
  Frame live;
  live.captured_at = at(0);
  live.sequence = 42;
  EXPECT_EQ(frame_id(live), "19700101T000000_000000-0000000000000042");
  EXPECT_EQ(frame_id(a).find('.'), std::string::npos);
}

TEST(FrameId, Rfc3339InUtcWithMicroseconds) {
  EXPECT_EQ(rfc3339(at(1'765'000'000'123'456)), "2025-12-06T05:46:40.123456Z");
  EXPECT_EQ(rfc3339(at(0)), "1970-01-01T00:00:00.000000Z");
}

TEST(ProcessFrame, GoodFrameGivesAModelAndAFullRecord) {
  Frame f;
  f.bgr = test::disc_image(2);
  f.origin = "x.png";
  f.sequence = 3;
  f.captured_at = at(1'765'000'000'000'000);
  const FrameResult r = process_frame(f, Params{}, "the-id");
  const nlohmann::json record = record_json(r);
  ASSERT_TRUE(r.ok()) << record.dump();
  EXPECT_EQ(record["id"], "the-id");
  EXPECT_EQ(record["input"], "x.png");
  EXPECT_EQ(record["frame"], 3);
  EXPECT_EQ(record["captured_at"], "2025-12-06T05:46:40.000000Z");
  EXPECT_EQ(record["params_hash"], params_hash(Params{}));
  EXPECT_EQ(record["vertices"].get<std::size_t>(), r.model->n_vertices());
  EXPECT_EQ(record["faces"].get<std::size_t>(), r.model->n_faces());
  EXPECT_TRUE(record["timings_ms"].contains("build_model"));
  EXPECT_GT(record["timings_ms"].size(), 2u);
  // The objects, each with its area and bounding box (one disc here).
  ASSERT_EQ(record["objects"].size(), 1u) << record.dump();
  EXPECT_GT(record["objects"][0]["area_px"].get<double>(), 100);
  ASSERT_EQ(record["objects"][0]["bbox"].size(), 4u);
}

// A red ball lit from the camera (V = n_z) on grey paper.
cv::Mat lit_ball() {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(150, 150, 150));
  const double radius = 80;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const double dx = x - 160.0, dy = y - 120.0, r2 = (dx * dx + dy * dy) / (radius * radius);
      if (r2 >= 1) continue;
      const double v = 250 * std::sqrt(1 - r2);  // a red paint, every channel shaded alike
      img.at<cv::Vec3b>(y, x) = {cv::saturate_cast<unsigned char>(0.1 * v),
                                 cv::saturate_cast<unsigned char>(0.1 * v),
                                 cv::saturate_cast<unsigned char>(v)};
    }
  }
  return img;
}

// Issue 9: the light color-sfs measured is in the record, a unit vector towards the lamp; a mode
// that measures none has no "light".
TEST(ProcessFrame, TheRecordHasTheLightTheModeMeasured) {
  Frame f;
  f.bgr = lit_ball();
  Params p;
  p.mode = "color-sfs";
  const nlohmann::json record = record_json(process_frame(f, p, "ball"));
  ASSERT_TRUE(record["ok"].get<bool>()) << record.dump();
  ASSERT_TRUE(record.contains("light")) << record.dump();
  ASSERT_EQ(record["light"].size(), 3u);
  const cv::Vec3d light(record["light"][0].get<double>(), record["light"][1].get<double>(),
                        record["light"][2].get<double>());
  EXPECT_NEAR(cv::norm(light), 1.0, 1e-6);
  EXPECT_GT(light[2], 0.995) << record["light"] << ": the ball is lit from the camera";
  EXPECT_LT(record["light_ambient"].get<double>(), 0.05);
  p.mode = "paper";
  const nlohmann::json paper = record_json(process_frame(f, p, "ball"));
  EXPECT_TRUE(paper["ok"].get<bool>());
  EXPECT_FALSE(paper.contains("light"));
}

// A frame above work_pixels is outlined reduced (issue 10): the record says by how much, as the
// CLI's --json does; a frame that failed has no model and no factor.
TEST(ProcessFrame, TheRecordSaysHowFarTheFrameWasReduced) {
  Frame f;
  f.bgr = cv::Mat(720, 1280, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::circle(f.bgr, {640, 360}, 150, cv::Scalar(40, 60, 200), cv::FILLED);
  Params p;
  p.mode = "color-sfs";  // work_pixels "auto": 640 x 480
  const nlohmann::json reduced = record_json(process_frame(f, p, "hd"));
  ASSERT_TRUE(reduced["ok"].get<bool>()) << reduced.dump();
  EXPECT_EQ(reduced["work_factor"], 2);
  p.mode = "paper";  // the paper's outline on the frame itself
  const nlohmann::json whole = record_json(process_frame(f, p, "hd"));
  ASSERT_TRUE(whole["ok"].get<bool>()) << whole.dump();
  EXPECT_EQ(whole["work_factor"], 1);
  f.bgr.setTo(cv::Scalar(200, 200, 200));
  p.mode = "color-sfs";
  const nlohmann::json empty = record_json(process_frame(f, p, "none"));
  EXPECT_FALSE(empty["ok"].get<bool>());
  EXPECT_FALSE(empty.contains("work_factor"));
}

// A background of another size than the frame fails that frame, with its record.
TEST(ProcessFrame, BackgroundOfAnotherSizeFailsTheFrameNotTheDaemon) {
  Frame f;
  f.bgr = test::disc_image(2);
  Params p;
  p.outline = "backdrop";
  const FrameResult r = process_frame(f, p, "bg", cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9)));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error_kind, ErrorKind::usage);
  EXPECT_NE(r.error.find("background is 10x10"), std::string::npos) << r.error;
}

TEST(ProcessFrame, FailuresAreRecordsNotExceptions) {
  Frame empty_scene;
  empty_scene.bgr = cv::Mat(100, 100, CV_8UC3, cv::Scalar(30, 30, 30));
  FrameResult r = process_frame(empty_scene, Params{}, "a");
  nlohmann::json record = record_json(r);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(record["error_kind"], "no_object");
  EXPECT_FALSE(record["ok"].get<bool>());

  Frame undecodable;
  undecodable.failure = Error(ErrorKind::bad_input, "not an image: empty data");
  r = process_frame(undecodable, Params{}, "b");
  record = record_json(r);
  EXPECT_EQ(record["error_kind"], "bad_input");
  EXPECT_EQ(record["error"], "not an image: empty data");
}

TEST(Status, JsonHasEveryFieldOfTheProtocol) {
  DaemonStatus s;
  s.frames_published = 4;
  const nlohmann::json j = status_json(s);
  for (const char* key :
       {"state", "started_at", "source_state", "frames_captured", "frames_published",
        "frames_dropped", "frames_failed", "reconnects", "fps", "last_error"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["last_error"].is_null());
  EXPECT_EQ(j["frames_published"], 4);
  EXPECT_NE(status_line(s).find("4 published"), std::string::npos);
}

TEST(Status, RateOverTheLastFiveSeconds) {
  const auto t0 = std::chrono::steady_clock::time_point(std::chrono::seconds(100));
  RateMeter m(t0);
  for (int i = 0; i < 10; ++i) m.tick(t0 + std::chrono::milliseconds(100 * i));
  EXPECT_DOUBLE_EQ(m.rate(t0 + std::chrono::seconds(1)), 10.0);  // 10 frames in the first second
  EXPECT_DOUBLE_EQ(m.rate(t0 + std::chrono::seconds(5)), 2.0);   // 10 in the last five
  EXPECT_DOUBLE_EQ(m.rate(t0 + std::chrono::seconds(10)), 0.0);
}

}  // namespace
}  // namespace shadescan
