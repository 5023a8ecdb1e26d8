// systemd/shadescand.service as systemd itself judges it: exposure score and verify.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "support.hpp"

namespace shadescan::test {
namespace {

struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

CommandResult run(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe))
    r.output.append(buffer, n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

bool have_systemd_analyze() { return run("command -v systemd-analyze").status == 0; }

fs::path unit() { return source_dir() / "systemd" / "shadescand.service"; }

TEST(SystemdUnit, ExposureIsAtMostOnePointFive) {
  if (!have_systemd_analyze()) GTEST_SKIP() << "systemd-analyze is not installed";
  const CommandResult r = run("systemd-analyze security --offline=yes '" + unit().string() + "'");
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.output, m, std::regex(R"(Overall exposure level for \S+: ([0-9.]+))")))
      << r.output;
  EXPECT_LE(std::stod(m[1]), 1.5) << r.output;
}

TEST(SystemdUnit, VerifyIsClean) {
  if (!have_systemd_analyze()) GTEST_SKIP() << "systemd-analyze is not installed";
  // verify wants ExecStart and ExecReload to exist: point them at the binary just built.
  TempDir dir;
  std::string text = read_file(unit());
  const std::string installed = "/usr/sbin/shadescand";
  for (std::size_t at = text.find(installed); at != std::string::npos;
       at = text.find(installed, at + 1))
    text.replace(at, installed.size(), daemon_binary().string());
  write_text(dir / "shadescand.service", text);
  const CommandResult r =
      run("systemd-analyze verify '" + (dir / "shadescand.service").string() + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");
}

TEST(SystemdUnit, HasTheDirectivesTheIssueAsksFor) {
  const std::string text = read_file(unit());
  for (const char* line :
       {"Type=notify", "WatchdogSec=", "Restart=on-failure", "User=shadescan",
        "SupplementaryGroups=video", "DeviceAllow=char-video4linux rw", "ProtectSystem=strict",
        "ReadWritePaths=/var/spool/shadescan", "NoNewPrivileges=yes",
        "SystemCallFilter=", "ExecReload=/usr/sbin/shadescand --reload $MAINPID"})
    EXPECT_NE(text.find(line), std::string::npos) << line;
}

TEST(SystemdUnit, SysusersAndTmpfilesParse) {
  const fs::path sysusers = source_dir() / "systemd" / "shadescan.sysusers.conf";
  if (run("command -v systemd-sysusers").status != 0) GTEST_SKIP() << "no systemd-sysusers";
  const CommandResult r = run("systemd-sysusers --dry-run '" + sysusers.string() + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Creating user 'shadescan'"), std::string::npos) << r.output;
  const std::string tmpfiles = read_file(source_dir() / "systemd" / "shadescan.tmpfiles.conf");
  EXPECT_NE(tmpfiles.find("d /var/spool/shadescan "), std::string::npos);
  EXPECT_NE(tmpfiles.find("d /var/spool/shadescan/inbox "), std::string::npos);
}

}  // namespace
}  // namespace shadescan::test
