// Model writers and readers. OpenMesh serialises .om, .ply and .stl into memory, tinygltf .glb
// (glb_file.hpp), and we write the bytes ourselves: that way every failure (EACCES, ENOSPC, ...)
// carries its errno, and no library leaves a half-written file of its own behind. .obj is
// written by hand (see obj_text).

#include "io/model_files.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define SHADESCAN_SANITIZER_HOOKS
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define SHADESCAN_SANITIZER_HOOKS
#endif
#endif
#ifdef SHADESCAN_SANITIZER_HOOKS
#include <sanitizer/common_interface_defs.h>
#endif

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <mutex>
#include <sstream>
#include <system_error>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/owned_fd.hpp"
#include "base/text.hpp"
#include "io/glb_file.hpp"
#include "io/model_transfer.hpp"
#include "io/ply_header.hpp"
#include "io/png_file.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using OpenMesh::IO::Options;

// OpenMesh's IOManager and its log streams are process-wide singletons: serialise their use,
// and keep their chatter ("#bytes written", reader warnings) off the user's stderr. The streams
// are disabled anew on every call because OpenMesh may re-enable them during a write.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : lock_(mutex()) {
    omlog().disable();
    omout().disable();
    omerr().disable();
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::scoped_lock<std::mutex> lock_;
};

// Removes the files written so far unless the whole model was written.
struct WrittenFiles {
  std::vector<fs::path> paths;
  bool complete = false;
  WrittenFiles() = default;
  WrittenFiles(const WrittenFiles&) = delete;
  WrittenFiles& operator=(const WrittenFiles&) = delete;
  ~WrittenFiles() {
    if (complete) return;
    for (const fs::path& p : paths) {
      std::error_code ignored;
      fs::remove(p, ignored);
    }
  }
};

void write_owned(WrittenFiles& written, const fs::path& path, std::string_view bytes,
                 bool durable) {
  // Durable before the caller renames it into place, so that a model that appeared is whole.
  shadescan::write_file(path, bytes, durable);
  written.paths.push_back(path);  // only now is the file ours to remove
}

Options om_options(const Model& m) {
  Options opt = Options::Binary;
  if (m.has_vertex_colors()) opt += Options::VertexColor;
  if (m.has_vertex_texcoords2D()) opt += Options::VertexTexCoord;
  if (m.has_vertex_normals()) opt += Options::VertexNormal;
  return opt;
}

Options ply_options(const Model& m) {
  Options opt = Options::Binary;
  if (m.has_vertex_colors()) opt += Options::VertexColor;
  if (m.has_vertex_normals()) opt += Options::VertexNormal;
  return opt;
}

// OpenMesh serialises into memory; its bool result is all it says about a failure.
std::string serialise(const Model& model, const std::string& format, Options opt) {
  std::ostringstream out(std::ios::out | std::ios::binary);
  bool ok = false;
  {
    const QuietOpenMesh quiet;
    ok = OpenMesh::IO::write_mesh(model, out, format, opt);
  }
  if (!ok || !out)
    throw Error(ErrorKind::io, "OpenMesh could not serialise the model as ." + format);
  return std::move(out).str();
}

// Shortest text that reads back as the same float, independent of the C++ locale.
void put(std::string& s, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

// OpenMesh 9.0's OBJ writer cannot reference a texture: it writes a material file (named
// `.mat`) only for face colours, with Kd entries and no map_Kd, and refuses vertex colours.
// One OBJ line: the tag, then the values separated by spaces.
void put_line(std::string& s, const char* tag, std::initializer_list<float> values) {
  s += tag;
  for (float x : values) {
    s += ' ';
    put(s, x);
  }
  s += '\n';
}

// The OBJ subset we need (v, vt, vn, one material, triangle faces) is a few lines of text.
std::string obj_text(const Model& m, const std::string& stem) {
  std::string s;
  s.reserve(m.n_vertices() * 96 + m.n_faces() * 40);
  s += "# shadescan model: " + std::to_string(m.n_vertices()) + " vertices, " +
       std::to_string(m.n_faces()) + " faces\n";
  s += "mtllib " + stem + ".mtl\n";
  for (const auto v : m.vertices()) {
    const auto& p = m.point(v);
    put_line(s, "v", {p[0], p[1], p[2]});
  }
  const bool has_uv = m.has_vertex_texcoords2D();
  const bool has_n = m.has_vertex_normals();
  if (has_uv) {
    for (const auto v : m.vertices()) {
      const auto& t = m.texcoord2D(v);
      put_line(s, "vt", {t[0], t[1]});
    }
  }
  if (has_n) {
    for (const auto v : m.vertices()) {
      const auto& n = m.normal(v);
      put_line(s, "vn", {n[0], n[1], n[2]});
    }
  }
  s += "usemtl " + stem + "\n";
  // One vt and one vn per vertex, so a corner's three indices are equal (OBJ counts from 1).
  for (const auto f : m.faces()) {
    s += 'f';
    for (const auto v : m.fv_range(f)) {
      const std::string i = std::to_string(v.idx() + 1);
      s += ' ';
      s += i;
      if (has_uv || has_n) s += '/';
      if (has_uv) s += i;
      if (has_n) s += "/" + i;
    }
    s += '\n';
  }
  return s;
}

std::string mtl_text(const std::string& stem) {
  // White diffuse, no specular: the texture alone gives the colour, as in the input image.
  return "newmtl " + stem + "\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd " + stem +
         ".png\n";
}

std::string png_bytes(const cv::Mat& texture) {
  if (texture.empty()) throw Error(ErrorKind::usage, "writing .obj needs the texture image");
  return encode_png(texture);
}

bool is_model_format(std::string_view f) {
  const auto& all = model_formats();
  return std::find(all.begin(), all.end(), f) != all.end();
}

}  // namespace

const std::vector<std::string>& model_formats() {
  static const std::vector<std::string> formats{"om", "ply", "obj", "stl", "glb"};
  return formats;
}

std::string format_of(const fs::path& path) {
  std::string ext = lowercase_extension(path);
  if (!is_model_format(ext))
    throw Error(ErrorKind::usage,
                "unknown model format of " + path.string() + ": use .om, .ply, .obj, .stl or .glb");
  return ext;
}

std::vector<fs::path> write_model(const Model& model, const fs::path& dir, const std::string& stem,
                                  std::string_view format, const cv::Mat& texture, bool durable) {
  if (!is_model_format(format))
    throw Error(ErrorKind::usage, "unknown model format \"" + std::string(format) + "\"");
  if (stem.empty() || stem.find('/') != std::string::npos)
    throw Error(ErrorKind::usage, "bad model file name \"" + stem + "\"");

  const std::string fmt(format);
  const fs::path model_path = dir / (stem + "." + fmt);
  WrittenFiles written;
  if (fmt == "om") {
    write_owned(written, model_path, serialise(model, fmt, om_options(model)), durable);
  } else if (fmt == "ply") {
    write_owned(written, model_path, serialise(model, fmt, ply_options(model)), durable);
  } else if (fmt == "stl") {
    // Facet normals come from the geometry: STL has no use for our vertex attributes.
    write_owned(written, model_path, serialise(model, fmt, Options::Binary), durable);
  } else if (fmt == "glb") {
    write_owned(written, model_path, glb_bytes(model, stem), durable);
  } else {
    const std::string png = png_bytes(texture);  // before any file exists: nothing to undo
    write_owned(written, model_path, obj_text(model, stem), durable);
    write_owned(written, dir / (stem + ".mtl"), mtl_text(stem), durable);
    write_owned(written, dir / (stem + ".png"), png, durable);
  }
  written.complete = true;
  return written.paths;
}

namespace {

Model requested_model() {
  Model m;
  m.request_vertex_colors();
  m.request_vertex_texcoords2D();
  m.request_vertex_normals();
  m.request_face_normals();
  return m;
}

// A reader's answer: 0 with the mesh as plain arrays (model_transfer.hpp), 3 when OpenMesh
// found no valid file, 5 when it threw.
struct ReaderAnswer {
  int code = 5;
  std::string bytes;
};

ReaderAnswer read_here(const fs::path& path) {
  try {
    Model m = requested_model();
    Options opt = Options::VertexColor;
    opt += Options::VertexTexCoord;
    opt += Options::VertexNormal;
    bool ok = false;
    {
      const QuietOpenMesh quiet;
      ok = OpenMesh::IO::read_mesh(m, path.string(), opt);
    }
    if (!ok) return {3, {}};
    return {0,
            flatten_model(m, {opt.check(Options::VertexColor), opt.check(Options::VertexTexCoord),
                              opt.check(Options::VertexNormal)})};
  } catch (...) {
    return {5, {}};
  }
}

// What a reader child does first: die by a signal quietly. A crash handler inherited from the
// parent (a fuzzer's, a crash reporter's) must not take this child's death for the parent's.
void become_reader_child() {
  for (const int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP})
    std::signal(sig, SIG_DFL);
#ifdef SHADESCAN_SANITIZER_HOOKS
  // Under a sanitizer, what it finds in OpenMesh here is this child's report: the fuzzer's death
  // callback (which saves the input as the parent's crash) is not this child's to run.
  __sanitizer_set_death_callback(nullptr);
#endif
}

bool write_all(int fd, std::string_view bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// In the child of read_model: reads the one file, writes the mesh to `out`, exits with the
// answer's code. Never returns.
[[noreturn]] void read_in_child(const fs::path& path, int out) {
  become_reader_child();
  const ReaderAnswer answer = read_here(path);
  if (answer.code != 0) std::_Exit(answer.code);
  std::_Exit(write_all(out, answer.bytes) ? 0 : 4);
}

// Reads from fd until EOF, or `want` bytes when want > 0; false at the deadline.
bool read_until(int fd, std::string& bytes, std::size_t want,
                std::chrono::steady_clock::time_point deadline) {
  for (char buffer[65536];;) {
    if (want > 0 && bytes.size() >= want) return true;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd pfd{fd, POLLIN, 0};
    const int wait_ms = static_cast<int>(std::min<std::int64_t>(left.count(), 1 << 30));
    if (::poll(&pfd, 1, wait_ms) < 0 && errno != EINTR) return true;
    if (pfd.revents == 0) continue;
    const std::size_t room =
        want > 0 ? std::min(sizeof buffer, want - bytes.size()) : sizeof buffer;
    const ssize_t n = ::read(fd, buffer, room);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
}

// The first megabyte of a file: a .ply header, comments and all, longer than that is refused.
std::string file_head(const fs::path& path, std::uintmax_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  // No more than the file holds: not a megabyte zeroed for every small .ply.
  std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(file_bytes, 1u << 20)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

// A reader that does not finish in this time is taken for one of OpenMesh's hangs: 2 s, and a
// second more for every 10 MB (a million-face .om reads in well under that).
std::chrono::steady_clock::time_point read_deadline(const fs::path& path) {
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  return std::chrono::steady_clock::now() +
         std::chrono::milliseconds(2000 + static_cast<std::int64_t>(ec ? 0 : bytes / 10'000));
}

[[noreturn]] void refuse(const fs::path& path, const std::string& why) {
  throw Error(ErrorKind::bad_input, "cannot read " + path.string() + ": " + why);
}

// What is checked before any reader runs: the format by the name, a regular file, and a .ply
// header against the grammar (the hangs of OpenMesh's .ply header reader that fuzzing found cost
// no time-out so). Returns the lowercase extension.
std::string check_model_file(const fs::path& path) {
  const std::string ext = lowercase_extension(path);
  if (!is_model_format(ext)) refuse(path, "not a model file");
  if (ext == "glb")
    refuse(path,
           ".glb is written for viewers, not read back; use the .om or .ply of the same "
           "model");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) refuse(path, ec ? ec.message() : "not a regular file");
  if (ext == "ply") {
    try {
      const std::uintmax_t bytes = fs::file_size(path, ec);
      check_ply_header(file_head(path, ec ? std::uintmax_t{1} << 20 : bytes), bytes);
    } catch (const Error& e) {
      refuse(path, e.what());
    }
  }
  return ext;
}

// The reader's answer, judged: `died` when it was killed by a signal or ended without answering.
// The arrays are checked in full before a mesh is built from them: the child's mesh may be as
// damaged as the file (fuzzing found faces naming vertices that were not there).
Model accept_answer(const fs::path& path, const std::string& ext, bool died, int code,
                    const std::string& bytes) {
  if (died || (code != 0 && code != 3))
    refuse(path, "damaged ." + ext + " file (its reader failed)");
  if (code == 3 || bytes.empty()) refuse(path, "not a valid ." + ext);
  std::string damage;
  try {
    const QuietOpenMesh quiet;  // add_face reports the faces it refuses on omerr
    return unflatten_model(bytes);
  } catch (const Error& e) {
    damage = e.what();
  }
  refuse(path, "damaged ." + ext + " file (" + damage + ")");
}

// The socket pair between a reader and its child; send() with MSG_NOSIGNAL, so that a child
// that died costs an error, not the parent's SIGPIPE.
std::pair<OwnedFd, OwnedFd> reader_sockets() {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    throw Error(ErrorKind::io, "socketpair: " + errno_text(errno));
  return {OwnedFd(fds[0]), OwnedFd(fds[1])};
}

void reap(pid_t child, int& status) {
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace

// OpenMesh's readers trust their input: fuzzing found a heap write out of bounds and an assert in
// the .om reader, and .ply headers its reader never returns from. A model file may come from
// anywhere, so OpenMesh reads it in a child process: a crash, abort or hang there costs a clear
// error here, not the program. The child hands the mesh back as plain arrays that are checked in
// full before a mesh is built from them.
Model read_model(const fs::path& path) {
  const std::string ext = check_model_file(path);
  auto [parent_end, child_end] = reader_sockets();
  const pid_t child = ::fork();
  if (child < 0) throw Error(ErrorKind::io, "fork: " + errno_text(errno));
  if (child == 0) {
    parent_end = OwnedFd();
    read_in_child(path, child_end.get());
  }
  child_end = OwnedFd();  // the child's end only: EOF when the child is done
  std::string bytes;
  const bool finished = read_until(parent_end.get(), bytes, 0, read_deadline(path));
  if (!finished) ::kill(child, SIGKILL);
  int status = 0;
  reap(child, status);
  if (!finished) refuse(path, "the reader did not finish (a damaged header?)");
  return accept_answer(path, ext, !WIFEXITED(status), WIFEXITED(status) ? WEXITSTATUS(status) : 0,
                       bytes);
}

// The child of a ModelReader: answers requests (a path's length, 8 bytes, then the path) with the
// code (1 byte), the length of the arrays (8 bytes) and the arrays, until its socket closes.
[[noreturn]] static void serve_reads(int fd) {
  become_reader_child();
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the reader
  for (;;) {
    std::string request;
    if (!read_until(fd, request, 8, std::chrono::steady_clock::time_point::max()) ||
        request.size() < 8)
      std::_Exit(0);
    std::uint64_t length = 0;
    std::memcpy(&length, request.data(), 8);
    std::string name;
    if (length == 0 || length > PATH_MAX ||
        !read_until(fd, name, length, std::chrono::steady_clock::time_point::max()) ||
        name.size() != length)
      std::_Exit(0);
    const ReaderAnswer answer = read_here(fs::path(name));
    std::string reply(9, '\0');
    reply[0] = static_cast<char>(answer.code);
    const std::uint64_t size = answer.bytes.size();
    std::memcpy(reply.data() + 1, &size, 8);
    if (!write_all(fd, reply) || !write_all(fd, answer.bytes)) std::_Exit(4);
  }
}

ModelReader::ModelReader() = default;

ModelReader::~ModelReader() { stop(); }

void ModelReader::stop() {
  if (child_ <= 0) return;
  socket_ = OwnedFd();  // the child reads EOF and exits
  int status = 0;
  reap(child_, status);
  child_ = -1;
  reads_ = 0;
}

void ModelReader::start() {
  auto [parent_end, child_end] = reader_sockets();
  const pid_t child = ::fork();
  if (child < 0) throw Error(ErrorKind::io, "fork: " + errno_text(errno));
  if (child == 0) {
    parent_end = OwnedFd();
    serve_reads(child_end.get());
  }
  child_ = child;
  socket_ = std::move(parent_end);
}

void ModelReader::forget_child() {
  socket_ = OwnedFd();
  child_ = -1;
  reads_ = 0;
}

Model ModelReader::read(const fs::path& path) {
  const std::string ext = check_model_file(path);
  if (child_ > 0 && reads_ >= kReadsPerChild) stop();
  // A child that died between two reads (the OOM killer, an operator's kill) died of no file:
  // the file is read by a new one, not refused as the file that killed it.
  int status = 0;
  if (child_ > 0 && ::waitpid(child_, &status, WNOHANG) == child_) forget_child();
  const std::string name = path.string();
  std::string request(8, '\0');
  const std::uint64_t length = name.size();
  std::memcpy(request.data(), &length, 8);
  request += name;
  if (child_ <= 0) start();
  // A request the child never took (it died just before) is sent once more, to a new child.
  if (!write_all(socket_.get(), request)) {
    stop();
    start();
    if (!write_all(socket_.get(), request)) {
      stop();
      throw Error(ErrorKind::io, "cannot hand " + name + " to a model reader");
    }
  }
  ++reads_;
  const auto deadline = read_deadline(path);
  std::string head;
  bool answered = read_until(socket_.get(), head, 9, deadline) && head.size() == 9;
  std::string bytes;
  if (answered) {
    std::uint64_t size = 0;
    std::memcpy(&size, head.data() + 1, 8);
    answered =
        size == 0 || (read_until(socket_.get(), bytes, size, deadline) && bytes.size() == size);
  }
  if (!answered) {
    // Dead (a crash in OpenMesh), hung or cut short: this child is done; the next read forks
    // another.
    const bool hung = ::waitpid(child_, &status, WNOHANG) == 0;
    if (hung) {
      ::kill(child_, SIGKILL);
      reap(child_, status);
    }
    forget_child();
    if (hung && std::chrono::steady_clock::now() >= deadline)
      refuse(path, "the reader did not finish (a damaged header?)");
    return accept_answer(path, ext, true, 0, {});
  }
  return accept_answer(path, ext, false, static_cast<unsigned char>(head[0]), bytes);
}

}  // namespace shadescan
