// sd_notify as systemd would see it: a datagram socket in NOTIFY_SOCKET receives READY=1, STATUS=
// with the counters, WATCHDOG=1 when WATCHDOG_USEC is set, and STOPPING=1.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>

#include "support.hpp"

namespace shadescan::test {
namespace {

using namespace std::chrono_literals;

class NotifySocket {
 public:
  explicit NotifySocket(const fs::path& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool bound() const { return bound_; }
  // Every message received within `wait`, joined by newlines.
  std::string drain(std::chrono::milliseconds wait) {
    std::string all;
    const auto deadline = std::chrono::steady_clock::now() + wait;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n > 0) all.append(buf, static_cast<std::size_t>(n)).push_back('\n');
    }
    return all;
  }

 private:
  fs::path path_;
  int fd_ = -1;
  bool bound_ = false;
};

TEST(Notify, ReadyStatusWatchdogAndStopping) {
  TempDir dir;
  NotifySocket socket(dir / "notify");
  ASSERT_TRUE(socket.bound());
  fs::create_directories(dir / "spool" / "inbox");
  write_text(dir / "cfg.toml", "[output]\nspool = \"" + (dir / "spool").string() + "\"\n");
  ::setenv("NOTIFY_SOCKET", (dir / "notify").c_str(), 1);
  ::setenv("WATCHDOG_USEC", "200000", 1);
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ASSERT_TRUE(daemon.started());
  std::string messages = socket.drain(2500ms);
  EXPECT_NE(messages.find("READY=1"), std::string::npos) << messages << daemon.log();
  EXPECT_NE(messages.find("STATUS=running: 0 published"), std::string::npos) << messages;
  EXPECT_NE(messages.find("WATCHDOG=1"), std::string::npos) << messages;
  drop_into(dir / "spool" / "inbox", "a.png", 1);
  messages = socket.drain(2000ms);
  EXPECT_NE(messages.find("STATUS=running: 1 published"), std::string::npos) << messages;
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait(5s), 0);
  messages = socket.drain(200ms);
  EXPECT_NE(messages.find("STOPPING=1"), std::string::npos) << messages;
}

TEST(FlowControl, LiveSourceLosesFramesAndCountsThem) {
  TempDir dir;
  fs::create_directory(dir / "frames");
  for (int i = 0; i < 5; ++i)
    write_disc(dir / "frames" / ("f" + std::to_string(i) + ".png"), i, 320);
  // As fast as the replay can decode, with camera semantics: the pipeline cannot keep up.
  write_text(dir / "cfg.toml", "[source]\nkind = \"replay\"\npath = \"" +
                                   (dir / "frames").string() +
                                   "\"\nfps = 0\nloop = 4\nlive = true\n[output]\nspool = \"" +
                                   (dir / "spool").string() + "\"\n");
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_EQ(daemon.wait(60s), 0) << daemon.log();
  const nlohmann::json s = read_json(dir / "spool" / "status.json");
  EXPECT_EQ(s["frames_captured"], 20);
  EXPECT_EQ(s["frames_published"].get<int>() + s["frames_dropped"].get<int>(), 20) << s.dump();
  EXPECT_GT(s["frames_dropped"].get<int>(), 0) << s.dump();
  EXPECT_EQ(names(dir / "spool" / "out", ".json").size(), s["frames_published"].get<std::size_t>());
}

}  // namespace
}  // namespace shadescan::test
