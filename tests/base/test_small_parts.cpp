// base/: text helpers, union-find, the FNV-1a hash.
#include <gtest/gtest.h>

#include "base/hash.hpp"
#include "base/text.hpp"
#include "base/union_find.hpp"

namespace shadescan {
namespace {

TEST(Text, JoinLowercaseExtension) {
  EXPECT_EQ(join({"om", "ply", "obj"}), "om, ply, obj");
  EXPECT_EQ(join({}), "");
  EXPECT_EQ(join({"a", "b"}, "|"), "a|b");
  EXPECT_EQ(lowercase_extension("out/a.PLY"), "ply");
  EXPECT_EQ(lowercase_extension("noext"), "");
  EXPECT_EQ(lowercase("MiXeD"), "mixed");
}

TEST(Text, ParseSizeTakesWidthXHeightAndNothingElse) {
  EXPECT_EQ(parse_size("480x360"), (std::pair{480, 360}));
  EXPECT_EQ(parse_size("1x8192"), (std::pair{1, 8192}));
  for (const char* bad : {"", "x", "480", "480x", "x360", "0x360", "480x0", "-480x360", "480x-360",
                          "+480x360", "480 x 360", " 480x360", "480x360 ", "480X360", "480x360x2",
                          "4.5x360", "480x360px", "99999999999x360"})
    EXPECT_EQ(parse_size(bad), std::nullopt) << bad;
}

// Issue 11 (log injection): a newline and "<0>" in an inbox name must not start a log line.
TEST(Text, PrintableEscapesControlBytesAndInvalidUtf8) {
  EXPECT_EQ(printable("plain name.png"), "plain name.png");
  EXPECT_EQ(printable("a\n<0>forged"), "a\\x0a<0>forged");
  EXPECT_EQ(printable("esc\x1b[31m del\x7f"), "esc\\x1b[31m del\\x7f");
  EXPECT_EQ(printable("back\\slash"), "back\\\\slash");
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x93\xb7"),
            "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x93\xb7");
  EXPECT_EQ(printable("bad\xff.png"), "bad\\xff.png");
  EXPECT_EQ(printable("cut\xe2\x82"), "cut\\xe2\\x82");             // sequence cut short
  EXPECT_EQ(printable("over\xc0\xaf"), "over\\xc0\\xaf");           // overlong '/'
  EXPECT_EQ(printable("surr\xed\xa0\x80"), "surr\\xed\\xa0\\x80");  // UTF-16 surrogate
  EXPECT_EQ(printable(std::string_view("nul\0x", 5)), "nul\\x00x");
}

TEST(UnionFind, JoinsSetsTransitively) {
  UnionFind u(6);
  u.unite(0, 1);
  u.unite(2, 3);
  u.unite(1, 3);
  EXPECT_EQ(u.find(0), u.find(2));
  EXPECT_NE(u.find(0), u.find(4));
  EXPECT_EQ(u.find(5), 5);
}

TEST(Fnv1a, KnownVectorsAndStableHex) {
  // The published FNV-1a 64 test vectors: "" and "a".
  EXPECT_EQ(Fnv1a().value(), 0xcbf29ce484222325ULL);
  Fnv1a a;
  a.add("a");
  EXPECT_EQ(a.value(), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(a.hex(), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace shadescan
