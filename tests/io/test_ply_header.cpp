// The .ply header check read_model makes before OpenMesh's reader sees a file: OpenMesh's own
// headers pass, and each header fuzzing found its reader hanging on is refused, with the reason.
#include <gtest/gtest.h>

#include <string>

#include "base/error.hpp"
#include "io/ply_header.hpp"
#include "support/error_kind.hpp"

namespace shadescan {
namespace {

using test::thrown_kind;

// The header OpenMesh writes for a coloured binary mesh of 4 vertices and 2 triangles.
const std::string header =
    "ply\n"
    "format binary_little_endian 1.0\n"
    "comment File exported by OpenMesh - www.openmesh.org\n"
    "element vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "end_header\n";
// 4 vertices of 15 bytes, 2 faces of a count byte (their indices are not counted).
constexpr std::uint64_t body = 4 * 15 + 2 * 1;

std::string why(const std::string& file, std::uint64_t size) {
  std::string msg;
  EXPECT_EQ(thrown_kind([&] { check_ply_header(file, size); }, &msg), ErrorKind::bad_input) << file;
  return msg;
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(PlyHeader, WellFormedHeadersPass) {
  EXPECT_NO_THROW(check_ply_header(header, header.size() + body + 24));
  EXPECT_NO_THROW(check_ply_header(with(header, "binary_little_endian", "ascii"),
                                   header.size() + 2 * (4 * 6 + 2)));
  std::string crlf;
  for (const char c : header) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_NO_THROW(check_ply_header(crlf, crlf.size() + body));
}

// tests/fuzz/crashes/model_read/ply-header-hang: the file ends inside a property line.
TEST(PlyHeader, HeaderCutShortIsRefused) {
  const std::string cut = header.substr(0, header.find("list") + 2);
  EXPECT_NE(why(cut, cut.size()).find("no end_header"), std::string::npos);
}

// Found by fuzzing: "element vertex \x11" "2" sent OpenMesh's reader into a loop.
TEST(PlyHeader, CountThatIsNotANumberIsRefused) {
  EXPECT_NE(why(with(header, "vertex 4",
                     "vertex \x11"
                     "2"),
                1000)
                .find("control byte"),
            std::string::npos);
  EXPECT_NE(why(with(header, "vertex 4", "vertex 4x"), 1000).find("element count"),
            std::string::npos);
  EXPECT_NE(why(with(header, "vertex 4", "vertex -4"), 1000).find("element count"),
            std::string::npos);
  EXPECT_NE(why(with(header, "vertex 4", "vertex 4294967296"), 1000).find("element count"),
            std::string::npos);
}

TEST(PlyHeader, CountsBeyondTheFileAreRefused) {
  const std::string msg = why(header, header.size() + body - 1);
  EXPECT_NE(msg.find("need 62 bytes, the file has 61"), std::string::npos) << msg;
  // Two billion vertices claimed by a file of a few hundred bytes.
  EXPECT_NE(why(with(header, "vertex 4", "vertex 2000000000"), 4096).find("need"),
            std::string::npos);
}

TEST(PlyHeader, EveryOtherBreakOfTheGrammarIsRefused) {
  EXPECT_NE(why("plx\n" + header.substr(4), 1000).find("start with ply"), std::string::npos);
  EXPECT_NE(why(with(header, " 1.0", " 2.0"), 1000).find("other than 1.0"), std::string::npos);
  EXPECT_NE(why(with(header, "binary_little_endian", "binary"), 1000).find("unknown format"),
            std::string::npos);
  EXPECT_NE(why(with(header, "property float y", "property floet y"), 1000).find("property line"),
            std::string::npos);
  EXPECT_NE(why(with(header, "list uchar int", "list uchar"), 1000).find("property line"),
            std::string::npos);
  EXPECT_NE(why(with(header, "element vertex 4\n", "property float w\nelement vertex 4\n"), 1000)
                .find("before any element"),
            std::string::npos);
  EXPECT_NE(why(with(header, "end_header", "end_header x"), 1000).find("after end_header"),
            std::string::npos);
  EXPECT_NE(why(with(header, "element face 2\n", "\nelement face 2\n"), 1000).find("empty line"),
            std::string::npos);
  EXPECT_NE(why(with(header, "element face 2", "elephant face 2"), 1000).find("unknown keyword"),
            std::string::npos);
  EXPECT_NE(why(with(header, "format binary_little_endian 1.0\n", ""), 1000).find("format"),
            std::string::npos);
  // An element of no property would let any count through: two billion vertices of nothing.
  EXPECT_NE(why("ply\nformat ascii 1.0\nelement vertex 2147483648\nend_header\n", 1000)
                .find("without properties"),
            std::string::npos);
  EXPECT_NE(why(with(header, "element face 2\n", "element nothing 5\nelement face 2\n"), 1000)
                .find("without properties"),
            std::string::npos);
  // Comments may come before the format line.
  EXPECT_NO_THROW(
      check_ply_header(with(header, "format", "comment first\nformat"), header.size() + 20 + body));
}

}  // namespace
}  // namespace shadescan
