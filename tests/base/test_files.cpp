// base/files.hpp: the one atomic write, staged files, reading only regular files.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "base/error.hpp"
#include "base/files.hpp"
#include "support/temp_dir.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(WriteFileAtomic, ReplacesTheTargetWholeAndLeavesNoTemporaryFile) {
  TempDir dir;
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second, longer");
  EXPECT_EQ(slurp(dir / "a.txt"), "second, longer");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"a.txt"});
  struct stat st {};
  ASSERT_EQ(::stat((dir / "a.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600: others read what we publish
}

TEST(WriteFileAtomic, StagesWhereToldAndNeverBesideTheTarget) {
  TempDir dir;
  fs::create_directory(dir / "tmp");
  fs::create_directory(dir / "out");
  write_file_atomic(dir / "out" / "r.json", "{}", dir / "tmp");
  EXPECT_EQ(entries(dir / "out"), std::vector<std::string>{"r.json"});
  EXPECT_TRUE(entries(dir / "tmp").empty());
}

TEST(WriteFileAtomic, FailureLeavesTheOldContentAndNothingElse) {
  TempDir dir;
  write_file_atomic(dir / "a.txt", "old");
  // The staging directory does not exist: nothing can be staged, the target stays.
  try {
    write_file_atomic(dir / "a.txt", "new", dir / "missing");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::io);
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(dir / "a.txt"), "old");
  // A target that is a directory cannot be replaced: the staged file goes away again.
  fs::create_directory(dir / "d");
  EXPECT_THROW(write_file_atomic(dir / "d", "x"), Error);
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"a.txt", "d"}));
}

TEST(WriteFileAtomic, TargetNamesUpToNameMaxWork) {
  TempDir dir;
  const std::string longest(255, 'n');  // NAME_MAX: the temporary name must not grow past it
  write_file_atomic(dir / longest, "x");
  EXPECT_EQ(slurp(dir / longest), "x");
  EXPECT_EQ(entries(dir.path()).size(), 1u);
}

TEST(StagedFile, NothingAppearsUntilCommitAndAnUncommittedOneIsRemoved) {
  TempDir dir;
  {
    StagedFile a(dir / "a", "A");
    StagedFile b(dir / "b", "B");
    EXPECT_FALSE(fs::exists(dir / "a"));
    EXPECT_EQ(entries(dir.path()).size(), 2u);  // two hidden temporary files
    a.commit();
    EXPECT_EQ(slurp(dir / "a"), "A");
  }
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"a"});  // b was never committed
}

TEST(ReadRegularFile, ReadsFilesAndRefusesEverythingElse) {
  TempDir dir;
  write_file_atomic(dir / "f", "bytes");
  const auto bytes = read_regular_file(dir / "f");
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "bytes");

  fs::create_symlink(dir / "f", dir / "link");
  EXPECT_EQ(read_regular_file(dir / "link").size(), 5u);
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  for (const auto& [path, limits, why] :
       {std::tuple{dir / "link", ReadLimits{.follow_symlinks = false}, "symbolic link"},
        std::tuple{dir / "fifo", ReadLimits{}, "a fifo"},
        std::tuple{dir.path(), ReadLimits{}, "a directory"},
        std::tuple{dir / "missing", ReadLimits{}, "No such file"},
        std::tuple{dir / "f", ReadLimits{.max_bytes = 4}, "over the limit of 4"}}) {
    try {
      read_regular_file(path, limits);
      ADD_FAILURE() << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::bad_input);
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

TEST(EnsureDirectory, CreatesParentsAndRefusesAFile) {
  TempDir dir;
  ensure_directory(dir / "a" / "b");
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
  write_file_atomic(dir / "file", "x");
  EXPECT_THROW(ensure_directory(dir / "file"), Error);
}

// output.metrics is refused at start through this: what it refuses, and that it leaves nothing.
TEST(CheckWritable, RefusesWhatAnAtomicWriteWouldFailOnAndLeavesNothing) {
  TempDir dir;
  check_writable(dir / "m.prom");
  EXPECT_TRUE(entries(dir.path()).empty());  // the probe is gone, the target never made
  write_file_atomic(dir / "m.prom", "old");
  check_writable(dir / "m.prom");
  EXPECT_EQ(slurp(dir / "m.prom"), "old");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"m.prom"});
  fs::create_directory(dir / "folder");
  write_file_atomic(dir / "file", "x");
  for (const auto& [path, why] :
       {std::pair{dir / "missing" / "m.prom", "No such file"},
        std::pair{dir / "folder", "is a directory"}, std::pair{dir / "file" / "m.prom", ""},
        // sysfs refuses new files even to root, for whom permission bits are no obstacle.
        std::pair{fs::path("/sys/shadescan-probe.prom"), "/sys"}}) {
    try {
      check_writable(path);
      ADD_FAILURE() << "accepted " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::io);
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"file", "folder", "m.prom"}));
}

}  // namespace
}  // namespace shadescan
