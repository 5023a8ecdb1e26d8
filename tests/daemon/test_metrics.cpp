// The Prometheus metrics file (output.metrics, daemon/metrics.hpp): checked by promtool, the
// parser and linter of Debian's prometheus package, and its numbers against what the real
// shadescand published in the spool.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "daemon/metrics.hpp"
#include "support.hpp"

namespace shadescan::test {
namespace {

using namespace std::chrono_literals;

// `promtool check metrics` on the file, fed on stdin. It exits 1 on a parse error and 3 on a lint
// finding (no HELP, a counter without _total, a wrong unit...); both fail, and so does a missing
// promtool: scripts/install-deps installs it.
void expect_promtool_accepts(const fs::path& file) {
  const CommandResult r = run_command(
      {"/bin/sh", "-c",
       "command -v promtool >/dev/null || { echo 'promtool not found: scripts/install-deps "
       "installs the prometheus package' >&2; exit 127; }; exec promtool check metrics < '" +
           file.string() + "'"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out + r.err, "") << "promtool has findings";
}

// The samples of a file promtool accepted, by series as written (`name{label="v",...}`).
std::map<std::string, double> samples(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.rfind(' ');
    out[line.substr(0, space)] = std::strtod(line.c_str() + space + 1, nullptr);
  }
  return out;
}

double value(const std::map<std::string, double>& m, const std::string& series) {
  const auto it = m.find(series);
  if (it != m.end()) return it->second;
  ADD_FAILURE() << "no sample " << series;
  return std::nan("");
}

std::string bound(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string replay_config(const fs::path& frames, const fs::path& spool, const std::string& extra) {
  return "[source]\nkind = \"replay\"\npath = \"" + frames.string() +
         "\"\nfps = 0\n[output]\nspool = \"" + spool.string() + "\"\n" + extra;
}

void copy_replay_frames(const fs::path& to, int count) {
  fs::create_directories(to);
  for (int i = 1; i <= count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%04d.png", i);
    fs::copy_file(source_dir() / "samples" / "replay" / name, to / name);
  }
}

TEST(Metrics, HistogramBoundsAreInclusiveUpperBounds) {
  Histogram h;
  h.observe(0.0005);   // le="0.0005"
  h.observe(0.00051);  // le="0.001"
  h.observe(10);       // the last bound
  h.observe(11);       // +Inf only
  h.observe(std::nan(""));
  EXPECT_EQ(h.counts[0], 2u);  // with the NaN, counted as 0
  EXPECT_EQ(h.counts[1], 1u);
  EXPECT_EQ(h.counts[duration_buckets.size() - 1], 1u);
  EXPECT_EQ(h.counts[duration_buckets.size()], 1u);
  EXPECT_EQ(h.count, 5u);
  EXPECT_DOUBLE_EQ(h.sum, 0.0005 + 0.00051 + 10 + 11);
}

TEST(Metrics, StageNamesAreCappedSoMemoryCannotGrow) {
  DaemonMetrics m;
  std::vector<StageTiming> timings;
  for (int i = 0; i < 100; ++i) timings.push_back({"stage" + std::to_string(i), 1.0});
  m.published(timings, std::chrono::system_clock::now());
  m.published(timings, std::chrono::system_clock::now());
  ASSERT_EQ(m.stages.size(), DaemonMetrics::max_stages);
  EXPECT_EQ(m.stages[0].stage, "stage0");
  EXPECT_EQ(m.stages[0].seconds.count, 2u);
  EXPECT_DOUBLE_EQ(m.stages[0].seconds.sum, 0.002);
}

// Every state of each enum-as-gauge, and label values that need escaping, through promtool.
TEST(Metrics, RenderedTextPassesPromtoolInEveryState) {
  TempDir dir;
  DaemonMetrics m;
  m.published({{"contour", 0.7}, {"odd \"stage\" \\ name", 2.0}}, std::chrono::system_clock::now());
  m.frame.observe(0.004);
  ++m.failed[ErrorKind::no_object];
  ++m.failed[ErrorKind::io];  // not one of the four a frame normally fails with: shown once seen
  const std::vector<std::string> source_states = {"opening", "streaming", "waiting", "disconnected",
                                                  "finished"};
  for (const DaemonState state :
       {DaemonState::starting, DaemonState::running, DaemonState::blocked, DaemonState::stopped}) {
    for (const std::string& source : source_states) {
      DaemonStatus s;
      s.state = state;
      s.source_kind = "v4l2";
      s.source_state = source;
      s.frames_captured = 9;
      s.frames_published = 1;
      s.frames_failed = 2;
      s.frames_dropped.superseded = 5;
      s.frames_dropped.damaged = 1;
      s.reconnects = 3;
      s.workers = 2;
      const std::string text = metrics_text(s, m);
      write_text(dir / "m.prom", text);
      expect_promtool_accepts(dir / "m.prom");
      const auto v = samples(text);
      for (const std::string& other : source_states)
        EXPECT_EQ(value(v, "shadescan_source_state{state=\"" + other + "\"}"),
                  other == source ? 1 : 0);
      EXPECT_EQ(value(v, std::string("shadescan_state{state=\"") + to_string(state) + "\"}"), 1);
      double states = 0;
      for (const auto& [series, n] : v)
        if (series.starts_with("shadescan_state{")) states += n;
      EXPECT_EQ(states, 1);
      EXPECT_EQ(value(v, "shadescan_frames_dropped_total{reason=\"superseded\"}"), 5);
      EXPECT_EQ(value(v, "shadescan_frames_dropped_total{reason=\"damaged\"}"), 1);
      EXPECT_EQ(value(v, "shadescan_reconnects_total"), 3);
      EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"no_object\"}"), 1);
      EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"bad_input\"}"), 0);
      EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"io\"}"), 1);
      EXPECT_EQ(value(v, "shadescan_source_info{kind=\"v4l2\"}"), 1);
      EXPECT_EQ(value(v,
                      "shadescan_stage_duration_seconds_count{stage=\"odd \\\"stage\\\" \\\\ "
                      "name\"}"),
                1);
      EXPECT_EQ(value(v, "shadescan_stage_duration_seconds_bucket{stage=\"contour\",le=\"0.001\"}"),
                1);
      EXPECT_EQ(
          value(v, "shadescan_stage_duration_seconds_bucket{stage=\"contour\",le=\"0.0005\"}"), 0);
      EXPECT_EQ(value(v, "shadescan_frame_duration_seconds_bucket{le=\"0.005\"}"), 1);
    }
  }
}

// Issue 13: a replay with failures; every count of the file against the records in out/, every
// stage's histogram against the records' timings_ms.
TEST(Metrics, ReplayCountsMatchTheSpoolAndPassPromtool) {
  TempDir dir;
  const fs::path frames = dir / "frames", spool = dir / "spool";
  copy_replay_frames(frames, 12);
  cv::imwrite((frames / "frame-0013.png").string(),
              cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 40, 40)));  // no object
  write_text(frames / "frame-0014.png", "garbage, not a png");      // bad input
  write_text(dir / "cfg.toml", replay_config(frames, spool, ""));
  const double before = unix_now();
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_EQ(daemon.wait(120s), 0) << daemon.log();
  const double after = unix_now();

  const fs::path file = spool / "metrics.prom";  // the default: <spool>/metrics.prom
  ASSERT_TRUE(fs::exists(file)) << daemon.log();
  expect_promtool_accepts(file);
  const auto v = samples(read_file(file));

  int published = 0;
  std::map<std::string, int> failed;                  // by error_kind
  std::map<std::string, std::vector<double>> stages;  // seconds, in publish order
  for (const std::string& name : names(spool / "out", ".json")) {
    const nlohmann::json r = read_json(spool / "out" / name);
    if (!r["ok"].get<bool>()) {
      ++failed[r["error_kind"].get<std::string>()];
      continue;
    }
    ++published;
    for (const auto& [stage, ms] : r["timings_ms"].items())
      stages[stage].push_back(ms.get<double>() / 1000);
  }
  ASSERT_EQ(published, 12) << daemon.log();
  ASSERT_EQ(failed, (std::map<std::string, int>{{"bad_input", 1}, {"no_object", 1}}));

  const nlohmann::json status = read_json(spool / "status.json");
  EXPECT_EQ(value(v, "shadescan_frames_captured_total"), 14);
  EXPECT_EQ(value(v, "shadescan_frames_captured_total"), status["frames_captured"].get<double>());
  EXPECT_EQ(value(v, "shadescan_frames_published_total"), published);
  EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"bad_input\"}"), 1);
  EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"no_object\"}"), 1);
  EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"usage\"}"), 0);
  EXPECT_EQ(value(v, "shadescan_frames_failed_total{error_kind=\"internal\"}"), 0);
  EXPECT_EQ(value(v, "shadescan_frames_dropped_total{reason=\"superseded\"}"), 0);
  EXPECT_EQ(value(v, "shadescan_frames_dropped_total{reason=\"damaged\"}"), 0);
  EXPECT_EQ(value(v, "shadescan_reconnects_total"), 0);
  EXPECT_EQ(value(v, "shadescan_frames_in_flight"), 0);
  EXPECT_EQ(value(v, "shadescan_source_info{kind=\"replay\"}"), 1);
  EXPECT_EQ(value(v, "shadescan_source_state{state=\"finished\"}"), 1);
  EXPECT_EQ(value(v, "shadescan_source_state{state=\"streaming\"}"), 0);
  EXPECT_EQ(value(v, "shadescan_state{state=\"stopped\"}"), 1);
  EXPECT_EQ(value(v, "shadescan_state{state=\"running\"}"), 0);
  EXPECT_EQ(value(v, "shadescan_frame_duration_seconds_count"), 14);  // every frame, ok or not

  const double started = value(v, "shadescan_start_time_seconds");
  const double last = value(v, "shadescan_last_success_timestamp_seconds");
  EXPECT_LE(before, started);
  EXPECT_LE(started, last);
  EXPECT_LE(last, after);

  // Each stage of the records, and no other, with the records' counts, sums and buckets.
  std::set<std::string> reported;
  for (const auto& [series, n] : v) {
    const std::string prefix = "shadescan_stage_duration_seconds_count{stage=\"";
    if (series.starts_with(prefix))
      reported.insert(series.substr(prefix.size(), series.size() - prefix.size() - 2));
  }
  std::set<std::string> recorded;
  for (const auto& [stage, seconds] : stages) recorded.insert(stage);
  EXPECT_EQ(reported, recorded);
  EXPECT_TRUE(recorded.contains("contour") && recorded.contains("build_model"));
  for (const auto& [stage, seconds] : stages) {
    const std::string label = "{stage=\"" + stage + "\"";
    EXPECT_EQ(value(v, "shadescan_stage_duration_seconds_count" + label + "}"), seconds.size());
    double sum = 0;
    for (const double s : seconds) sum += s;
    EXPECT_NEAR(value(v, "shadescan_stage_duration_seconds_sum" + label + "}"), sum, 1e-9);
    for (const double le : duration_buckets) {
      const auto within =
          std::count_if(seconds.begin(), seconds.end(), [&](double s) { return s <= le; });
      EXPECT_EQ(value(v, "shadescan_stage_duration_seconds_bucket" + label + ",le=\"" + bound(le) +
                             "\"}"),
                within)
          << stage << " le " << le;
    }
    EXPECT_EQ(value(v, "shadescan_stage_duration_seconds_bucket" + label + ",le=\"+Inf\"}"),
              seconds.size());
  }
  // The default file is staged in tmp/, as status.json is: nothing else is left in the spool.
  EXPECT_TRUE(names(spool / "tmp").empty());
  for (const std::string& name : names(spool)) EXPECT_NE(name[0], '.') << name;
}

// output.metrics set: the file is written there (a collector's folder), not in the spool, and the
// folder holds nothing else, neither the start-up probe nor a staged copy.
TEST(Metrics, SetPathIsWrittenThereAndNothingElseIsLeftInItsFolder) {
  TempDir dir;
  const fs::path collector = dir / "collector", spool = dir / "spool";
  fs::create_directories(collector);
  copy_replay_frames(dir / "frames", 2);
  write_text(dir / "cfg.toml",
             replay_config(dir / "frames", spool,
                           "metrics = \"" + (collector / "shadescan.prom").string() + "\"\n"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_EQ(daemon.wait(60s), 0) << daemon.log();
  EXPECT_EQ(names(collector), std::vector<std::string>{"shadescan.prom"});
  EXPECT_FALSE(fs::exists(spool / "metrics.prom"));
  expect_promtool_accepts(collector / "shadescan.prom");
  const auto v = samples(read_file(collector / "shadescan.prom"));
  EXPECT_EQ(value(v, "shadescan_frames_published_total"), 2);
  EXPECT_EQ(value(v, "shadescan_stage_duration_seconds_count{stage=\"contour\"}"), 2);
}

// The file follows the daemon while it runs, and a write that fails (the collector's folder gone)
// is logged once, not at every update, while publishing goes on; the file comes back with it.
TEST(Metrics, UpdatedWhileRunningAndAFailedWriteIsLoggedNotFatal) {
  TempDir dir;
  const fs::path inbox = dir / "inbox", spool = dir / "spool", collector = dir / "collector";
  fs::create_directories(inbox);
  fs::create_directories(collector);
  const fs::path file = collector / "shadescan.prom";
  write_text(dir / "cfg.toml", "[source]\nkind = \"watch\"\ninbox = \"" + inbox.string() +
                                   "\"\n[output]\nspool = \"" + spool.string() +
                                   "\"\nmetrics = \"" + file.string() + "\"\n");
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  const auto published = [&] {
    if (!fs::exists(file)) return -1.0;
    const auto v = samples(read_file(file));
    const auto it = v.find("shadescan_frames_published_total");
    return it == v.end() ? -1.0 : it->second;
  };
  ASSERT_TRUE(wait_until([&] { return published() == 0; }, 20s)) << daemon.log();
  drop_into(inbox, "a.png", 1);
  ASSERT_TRUE(wait_until([&] { return published() == 1; }, 20s)) << daemon.log();
  expect_promtool_accepts(file);
  {
    const auto v = samples(read_file(file));
    EXPECT_EQ(value(v, "shadescan_state{state=\"running\"}"), 1);
    EXPECT_EQ(value(v, "shadescan_source_state{state=\"streaming\"}"), 1);
    EXPECT_EQ(value(v, "shadescan_source_info{kind=\"watch\"}"), 1);
    EXPECT_GT(value(v, "shadescan_last_success_timestamp_seconds"), 0);
  }

  fs::remove_all(collector);
  drop_into(inbox, "b.png", 2);
  ASSERT_TRUE(wait_until([&] { return names(spool / "out", ".json").size() == 2; }, 20s))
      << daemon.log();
  const auto errors = [&] {
    const std::string log = daemon.log();
    std::size_t n = 0;
    for (std::size_t at = log.find("<3>metrics: "); at != std::string::npos;
         at = log.find("<3>metrics: ", at + 1))
      ++n;
    return n;
  };
  ASSERT_TRUE(wait_until([&] { return errors() > 0; }, 10s)) << daemon.log();
  // Three more status updates, each a failed metrics write.
  for (int i = 0; i < 3; ++i) {
    const std::string updated = read_json(spool / "status.json")["updated_at"];
    ASSERT_TRUE(
        wait_until([&] { return read_json(spool / "status.json")["updated_at"] != updated; }, 10s));
  }
  EXPECT_TRUE(daemon.running());
  EXPECT_NE(daemon.log().find(collector.string()), std::string::npos) << daemon.log();
  // Once per distinct message: a second only if the folder went between a write's two steps.
  EXPECT_LE(errors(), 2u) << daemon.log();

  fs::create_directories(collector);
  ASSERT_TRUE(wait_until([&] { return published() == 2; }, 20s)) << daemon.log();
  daemon.signal(SIGTERM);
  ASSERT_EQ(daemon.wait(10s), 0) << daemon.log();
  expect_promtool_accepts(file);
  EXPECT_EQ(value(samples(read_file(file)), "shadescan_state{state=\"stopped\"}"), 1);
}

// SIGHUP with another output.metrics: the file moves, the old one is removed rather than left to
// be read on with frozen numbers.
TEST(Metrics, AReloadThatMovesTheFileRemovesTheOldOne) {
  TempDir dir;
  const fs::path inbox = dir / "inbox", spool = dir / "spool";
  fs::create_directories(inbox);
  const auto config = [&](const std::string& output) {
    return "[source]\nkind = \"watch\"\ninbox = \"" + inbox.string() + "\"\n[output]\nspool = \"" +
           spool.string() + "\"\n" + output;
  };
  write_text(dir / "cfg.toml", config(""));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(wait_until([&] { return fs::exists(spool / "metrics.prom"); }, 20s)) << daemon.log();
  write_text(dir / "cfg.toml", config("metrics = \"" + (dir / "moved.prom").string() + "\"\n"));
  daemon.signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "moved.prom"); }, 20s)) << daemon.log();
  ASSERT_TRUE(wait_until([&] { return !fs::exists(spool / "metrics.prom"); }, 20s)) << daemon.log();
  drop_into(inbox, "a.png", 1);
  ASSERT_TRUE(wait_until(
      [&] {
        const auto v = samples(read_file(dir / "moved.prom"));
        const auto it = v.find("shadescan_frames_published_total");
        return it != v.end() && it->second == 1;
      },
      20s))
      << daemon.log();
  daemon.signal(SIGTERM);
  ASSERT_EQ(daemon.wait(10s), 0) << daemon.log();
  expect_promtool_accepts(dir / "moved.prom");
  EXPECT_FALSE(fs::exists(spool / "metrics.prom"));
}

// Issue 13: an unwritable output.metrics is refused at start with file, line and key, exit 2,
// before the spool is made; --check-config says the same.
TEST(Metrics, UnwritablePathIsRefusedAtStartWithFileLineAndKey) {
  TempDir dir;
  fs::create_directories(dir / "folder");
  for (const std::string& metrics :
       {(dir / "missing" / "m.prom").string(), (dir / "folder").string(),
        // sysfs refuses new files even to root, for whom permission bits are no obstacle.
        std::string("/sys/shadescan.prom")}) {
    write_text(dir / "cfg.toml", "[source]\nkind = \"watch\"\n[output]\nspool = \"" +
                                     (dir / "spool").string() + "\"\nmetrics = \"" + metrics +
                                     "\"\n");
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{}, std::vector<std::string>{"--check-config"}}) {
      DaemonProcess daemon(dir / "cfg.toml", dir / "log", extra);
      ASSERT_EQ(daemon.wait(10s), 2) << metrics << "\n" << daemon.log();
      const std::string log = daemon.log();
      EXPECT_NE(log.find((dir / "cfg.toml").string() + ":5: output.metrics: "), std::string::npos)
          << log;
      EXPECT_NE(log.find(metrics.substr(0, metrics.rfind('/'))), std::string::npos) << log;
      EXPECT_FALSE(fs::exists(dir / "spool"));
      fs::remove(dir / "log");
    }
  }
}

}  // namespace
}  // namespace shadescan::test
