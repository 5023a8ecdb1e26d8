#pragma once
// Writing and reading models. Formats are chosen by name: "om", "ply", "obj", "stl", "glb".

#include <sys/types.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "base/owned_fd.hpp"
#include "io/model.hpp"

namespace shadescan {

const std::vector<std::string>& model_formats();

// The format named by a path's extension ("out/a.PLY" -> "ply"); throws Error(usage) if none.
std::string format_of(const std::filesystem::path& path);

// Writes `dir/stem.format`: .om binary with vertex colours, texcoords and normals; .ply binary
// with colours; .obj with `stem.mtl` and the texture `stem.png` (from `texture`, BGR); .stl
// binary; .glb binary glTF 2.0 with colours, normals and texcoords (glb_file.hpp: its axes).
// Returns every file written, the model file first. Nothing is printed on stderr. Files are
// written in place, fsynced when `durable` (the daemon's spool promises that a published model
// survives a power loss; a command-line run, like cp, does not): callers that publish
// atomically pass a staging directory and rename (commit_file). Throws Error(io) when a file
// cannot be written (nothing is left behind then).
std::vector<std::filesystem::path> write_model(const Model& model, const std::filesystem::path& dir,
                                               const std::string& stem, std::string_view format,
                                               const cv::Mat& texture, bool durable = true);

// Reads a model written by write_model (.om, .ply with what they hold; .obj and .stl positions;
// not .glb). Throws Error(bad_input) when the file cannot be read. OpenMesh reads the file in a
// child process, forked for this one read.
Model read_model(const std::filesystem::path& path);

// read_model for a caller reading many files (the model_read fuzz target: a fork per file was
// 25 ms of each of its executions): one child process reads them all, and a new one is forked
// after a child crashed, hung or read kReadsPerChild files, and when one died between two reads
// (its death then costs no file a refusal). The same checks and answers as read_model; Error(io)
// when no child can be started. Not for use from several threads at once.
class ModelReader {
 public:
  static constexpr int kReadsPerChild = 1000;  // bounds what a child's heap may gather
  ModelReader();
  ~ModelReader();
  ModelReader(const ModelReader&) = delete;
  ModelReader& operator=(const ModelReader&) = delete;
  Model read(const std::filesystem::path& path);

 private:
  void start();
  void stop();
  void forget_child();  // after the child was reaped
  pid_t child_ = -1;
  OwnedFd socket_;
  int reads_ = 0;
};

}  // namespace shadescan
