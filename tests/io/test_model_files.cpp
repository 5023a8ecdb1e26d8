// Model writers and readers on a hand-made two-triangle model: files, round trips, a quiet
// stderr, and nothing left behind when a write fails.
#include <gtest/gtest.h>
#include <sys/types.h>
#include <unistd.h>

#include <csignal>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "io/model_files.hpp"
#include "support/error_kind.hpp"
#include "support/two_triangle_model.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

using test::two_triangles;

cv::Mat texture() { return cv::Mat(20, 40, CV_8UC3, cv::Scalar(30, 60, 90)); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Redirects fd 2 into a temporary file for its lifetime; `text()` returns what was written.
class CapturedStderr {
 public:
  CapturedStderr() : file_(std::tmpfile()), saved_(::dup(2)) {
    std::fflush(stderr);
    ::dup2(::fileno(file_), 2);
  }
  ~CapturedStderr() {
    restore();
    std::fclose(file_);
  }
  std::string text() {
    restore();
    std::rewind(file_);
    std::string s;
    for (int c; (c = std::fgetc(file_)) != EOF;) s += static_cast<char>(c);
    return s;
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::cerr.flush();
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    saved_ = -1;
  }
  std::FILE* file_;
  int saved_;
};

class ModelIo : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "shadescan-model-io-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir = tmpl;
  }
  void TearDown() override { fs::remove_all(dir); }
  std::vector<fs::path> files_in_dir() const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    return out;
  }
  fs::path dir;
  Model model = two_triangles();
};

// Found by fuzzing (tests/fuzz/crashes/model_read, issue 11: `render` crashed on 11 of 400
// mutated model files): OpenMesh's .om reader wrote out of bounds or asserted, its .ply header
// reader never returned. Each is now a clear bad_input, and this process lives on.
// The model files of the fuzz target's reproducers (tests/fuzz/crashes/model_read; an input is a
// format byte, then the file), each written into `dir` as `stem` with its format's extension.
std::vector<fs::path> reproducer_files(const fs::path& dir, const std::string& stem) {
  const char* source = std::getenv("SHADESCAN_SOURCE_DIR");
  if (source == nullptr) ADD_FAILURE() << "run through ctest";
  static const char* const formats[4] = {"om", "ply", "obj", "stl"};
  std::vector<fs::path> out;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(source ? source : ".") / "tests" /
                                                  "fuzz" / "crashes" / "model_read")) {
    if (entry.path().extension() == ".md") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    if (bytes.empty()) {
      ADD_FAILURE() << entry.path() << " is empty";
      continue;
    }
    out.push_back(dir / (stem + std::to_string(n++) + "." +
                         formats[static_cast<unsigned char>(bytes[0]) % 4]));
    std::ofstream(out.back(), std::ios::binary) << bytes.substr(1);
  }
  return out;
}

TEST(ModelRead, DamagedFilesOpenMeshCannotReadSafelyAreBadInput) {
  const fs::path dir =
      fs::temp_directory_path() / ("shadescan-model-read-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int tried = 0;
  for (const fs::path& file : reproducer_files(dir, "model")) {
    std::string msg;
    EXPECT_EQ(test::thrown_kind([&] { read_model(file); }, &msg), ErrorKind::bad_input) << file;
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    ++tried;
  }
  fs::remove_all(dir);
  EXPECT_GE(tried, 3);
}

// One ModelReader for many files, as the fuzz target reads: between good files, each damaged
// file the fuzzing found (OpenMesh asserting or writing out of bounds in the child, a .ply
// header it never returns from) is refused as read_model refuses it, and the next good file
// still reads, in a new child where the old one died.
TEST_F(ModelIo, AReaderOfManyFilesAnswersAsReadModelAndOutlivesItsChildsCrashes) {
  write_model(model, dir, "good", "om", {});
  write_model(model, dir, "good", "ply", {});
  ModelReader reader;
  const auto expect_good = [&](const fs::path& file) {
    const Model back = reader.read(file);
    EXPECT_EQ(back.n_vertices(), 4u) << file;
    EXPECT_EQ(back.n_faces(), 2u) << file;
    EXPECT_EQ(back.point(back.vertex_handle(2)), model.point(model.vertex_handle(2))) << file;
  };
  expect_good(dir / "good.om");
  int bad = 0;
  for (const fs::path& file : reproducer_files(dir, "bad")) {
    std::string from_reader, from_read_model;
    EXPECT_EQ(test::thrown_kind([&] { reader.read(file); }, &from_reader), ErrorKind::bad_input)
        << file;
    EXPECT_EQ(test::thrown_kind([&] { read_model(file); }, &from_read_model), ErrorKind::bad_input);
    EXPECT_EQ(from_reader, from_read_model) << file;
    expect_good(dir / (bad % 2 == 0 ? "good.ply" : "good.om"));
    ++bad;
  }
  EXPECT_GE(bad, 3);
  // Garbage that OpenMesh refuses without dying, then more good files in the same child.
  std::ofstream(dir / "junk.om", std::ios::binary) << "not an OpenMesh file at all";
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { reader.read(dir / "junk.om"); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("not a valid .om"), std::string::npos) << msg;
  for (int i = 0; i < 5; ++i) expect_good(dir / "good.ply");
}

// The processes this one has forked and not yet reaped (zombies included).
std::vector<pid_t> children() {
  std::vector<pid_t> out;
  for (const auto& task : fs::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "children");
    for (pid_t pid = 0; in >> pid;) out.push_back(pid);
  }
  return out;
}

// The state letter of /proc/<pid>/stat ('Z' for a zombie), or 0 when it is gone.
char process_state(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const std::size_t close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() ? 0 : line[close + 2];
}

// A reader child killed from outside while idle (the OOM killer, an operator) is no fault of the
// next file: that file still reads, in a new child.
TEST_F(ModelIo, AReaderWhoseChildWasKilledBetweenReadsReadsTheNextFile) {
  write_model(model, dir, "good", "om", {});
  ModelReader reader;
  ASSERT_EQ(reader.read(dir / "good.om").n_faces(), 2u);
  const std::vector<pid_t> kids = children();
  ASSERT_EQ(kids.size(), 1u);
  ASSERT_EQ(::kill(kids[0], SIGKILL), 0);
  for (int i = 0; i < 500 && process_state(kids[0]) != 'Z'; ++i) ::usleep(10'000);
  ASSERT_EQ(process_state(kids[0]), 'Z');
  for (int i = 0; i < 3; ++i) {
    const Model back = reader.read(dir / "good.om");
    EXPECT_EQ(back.n_faces(), 2u);
    EXPECT_EQ(back.point(back.vertex_handle(2)), model.point(model.vertex_handle(2)));
  }
  const std::vector<pid_t> now = children();
  ASSERT_EQ(now.size(), 1u);  // the dead child reaped, one new one
  EXPECT_NE(now[0], kids[0]);
}

TEST(ModelFormats, ListAndExtensions) {
  EXPECT_EQ(model_formats(), (std::vector<std::string>{"om", "ply", "obj", "stl", "glb"}));
  EXPECT_EQ(format_of("out/a.PLY"), "ply");
  EXPECT_EQ(format_of("m.om"), "om");
  EXPECT_EQ(format_of("/x/y.Obj"), "obj");
  EXPECT_EQ(format_of("s.stl"), "stl");
  EXPECT_EQ(format_of("w.GLB"), "glb");
  for (const char* bad : {"model.txt", "model", "dir.om/", "a.om.gz", "a.gltf", "a.png"}) {
    std::string msg;
    EXPECT_EQ(test::thrown_kind([&] { format_of(bad); }, &msg), ErrorKind::usage) << bad;
    EXPECT_NE(msg.find(bad), std::string::npos) << msg;
  }
}

TEST_F(ModelIo, EachFormatWritesNonEmptyFilesModelFirst) {
  for (const std::string& f : model_formats()) {
    const auto files = write_model(model, dir, "m", f, texture());
    ASSERT_FALSE(files.empty()) << f;
    EXPECT_EQ(files.front(), dir / ("m." + f));
    for (const auto& p : files) {
      EXPECT_TRUE(fs::is_regular_file(p)) << p;
      EXPECT_GT(fs::file_size(p), 0u) << p;
    }
    EXPECT_EQ(files.size(), f == "obj" ? 3u : 1u) << f;
  }
  EXPECT_EQ(files_in_dir().size(), 7u);  // om, ply, stl, glb, obj + mtl + png
}

TEST_F(ModelIo, OmRoundTripKeepsEverything) {
  write_model(model, dir, "m", "om", {});
  const Model back = read_model(dir / "m.om");
  ASSERT_EQ(back.n_vertices(), 4u);
  ASSERT_EQ(back.n_faces(), 2u);
  ASSERT_TRUE(back.has_vertex_colors());
  ASSERT_TRUE(back.has_vertex_texcoords2D());
  ASSERT_TRUE(back.has_vertex_normals());
  for (const auto v : model.vertices()) {
    const auto w = back.vertex_handle(static_cast<unsigned>(v.idx()));
    EXPECT_EQ(back.point(w), model.point(v));
    EXPECT_EQ(back.color(w), model.color(v));
    EXPECT_EQ(back.texcoord2D(w), model.texcoord2D(v));
    EXPECT_NEAR((back.normal(w) - model.normal(v)).norm(), 0.0f, 1e-6f);
  }
}

TEST_F(ModelIo, PlyRoundTripKeepsCountsAndColours) {
  write_model(model, dir, "m", "ply", {});
  EXPECT_NE(slurp(dir / "m.ply").find("format binary_little_endian"), std::string::npos);
  const Model back = read_model(dir / "m.ply");
  ASSERT_EQ(back.n_vertices(), 4u);
  ASSERT_EQ(back.n_faces(), 2u);
  ASSERT_TRUE(back.has_vertex_colors());
  for (const auto v : model.vertices()) {
    const auto w = back.vertex_handle(static_cast<unsigned>(v.idx()));
    EXPECT_EQ(back.point(w), model.point(v));
    EXPECT_EQ(back.color(w), model.color(v));
  }
}

TEST_F(ModelIo, ObjReferencesItsMaterialAndTexture) {
  const auto files = write_model(model, dir, "scan", "obj", texture());
  ASSERT_EQ(files, (std::vector<fs::path>{dir / "scan.obj", dir / "scan.mtl", dir / "scan.png"}));
  const std::string obj = slurp(dir / "scan.obj");
  EXPECT_NE(obj.find("mtllib scan.mtl\n"), std::string::npos);
  EXPECT_NE(obj.find("usemtl scan\n"), std::string::npos);
  EXPECT_NE(obj.find("vt 1 1\n"), std::string::npos);
  EXPECT_NE(obj.find("vn "), std::string::npos);
  EXPECT_NE(obj.find("v 4 2 3\n"), std::string::npos);
  EXPECT_NE(obj.find("f 1/1/1 2/2/2 3/3/3\n"), std::string::npos);
  EXPECT_NE(obj.find("f 1/1/1 3/3/3 4/4/4\n"), std::string::npos);
  const std::string mtl = slurp(dir / "scan.mtl");
  EXPECT_NE(mtl.find("newmtl scan\n"), std::string::npos);
  EXPECT_NE(mtl.find("map_Kd scan.png\n"), std::string::npos);
  const cv::Mat png = cv::imread((dir / "scan.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.size(), texture().size());
  EXPECT_EQ(png.at<cv::Vec3b>(3, 3), cv::Vec3b(30, 60, 90));

  const Model back = read_model(dir / "scan.obj");
  EXPECT_EQ(back.n_vertices(), 4u);
  EXPECT_EQ(back.n_faces(), 2u);
  EXPECT_EQ(back.point(back.vertex_handle(2)), Model::Point(4, 2, 3));
}

TEST_F(ModelIo, StlIsBinaryWithTwoFacets) {
  write_model(model, dir, "m", "stl", {});
  // Binary STL: 80-byte header, facet count, 50 bytes per facet.
  EXPECT_EQ(fs::file_size(dir / "m.stl"), 80u + 4u + 2u * 50u);
  const Model back = read_model(dir / "m.stl");
  EXPECT_EQ(back.n_faces(), 2u);
  EXPECT_EQ(back.n_vertices(), 4u);
}

TEST_F(ModelIo, StderrStaysEmpty) {
  CapturedStderr err;
  for (int round = 0; round < 2; ++round) {  // OpenMesh's log switch was seen to last one write
    for (const std::string& f : model_formats()) {
      const std::string stem = round == 0 ? "first" : "second";
      write_model(model, dir, stem, f, texture());
      if (f != "glb") read_model(dir / (stem + "." + f));  // written, never read (test_glb_file)
    }
  }
  EXPECT_EQ(err.text(), "");
}

TEST_F(ModelIo, MissingDirectoryIsIoErrorAndWritesNothing) {
  for (const std::string& f : model_formats()) {
    std::string msg;
    EXPECT_EQ(
        test::thrown_kind([&] { write_model(model, dir / "absent", "m", f, texture()); }, &msg),
        ErrorKind::io);
    EXPECT_NE(msg.find((dir / "absent").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
  EXPECT_TRUE(files_in_dir().empty());
}

TEST_F(ModelIo, FailureAfterTheFirstFileRemovesWhatWasWritten) {
  // The .mtl cannot be created (a directory holds its name) after the .obj was written.
  fs::create_directory(dir / "m.mtl");
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { write_model(model, dir, "m", "obj", texture()); }, &msg),
            ErrorKind::io);
  EXPECT_NE(msg.find("m.mtl"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "m.obj"));
  EXPECT_FALSE(fs::exists(dir / "m.png"));
  EXPECT_EQ(files_in_dir(), std::vector<fs::path>{dir / "m.mtl"});  // not ours: left alone
}

TEST_F(ModelIo, BadArgumentsAreUsageErrors) {
  EXPECT_EQ(test::thrown_kind([&] { write_model(model, dir, "m", "vrml", texture()); }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] { write_model(model, dir, "", "om", texture()); }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([&] { write_model(model, dir, "m", "obj", cv::Mat()); }),
            ErrorKind::usage);
  EXPECT_TRUE(files_in_dir().empty());
}

TEST_F(ModelIo, UnreadableModelsAreBadInput) {
  std::ofstream(dir / "junk.om") << "this is not an OpenMesh file";
  std::ofstream(dir / "junk.ply") << "ply\nformat nonsense\n";
  fs::create_directory(dir / "folder.om");
  for (const fs::path& p : {dir / "junk.om", dir / "junk.ply", dir / "folder.om", dir / "absent.om",
                            dir / "notes.txt"}) {
    std::string msg;
    EXPECT_EQ(test::thrown_kind([&] { read_model(p); }, &msg), ErrorKind::bad_input) << p;
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace shadescan
