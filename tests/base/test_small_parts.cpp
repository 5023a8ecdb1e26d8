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
