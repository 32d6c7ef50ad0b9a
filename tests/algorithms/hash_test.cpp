#include "algorithms/hash.hpp"

#include <gtest/gtest.h>

#include <string>

namespace evo::algorithms {
namespace {

TEST(Fnv1a, MatchesThePublishedReferenceValues) {
  // The FNV authors' test vectors (64-bit FNV-1a).
  static_assert(fnv1a("") == 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ULL);
}

TEST(Fnv1a, HashesBytesNotCharacterSigns) {
  // Bytes above 0x7f are folded in as unsigned values, the same on every platform.
  const std::string high = "\xff\x80";
  std::uint64_t h = kFnv1aOffsetBasis;
  h = fnv1a_step(h, 0xff);
  h = fnv1a_step(h, 0x80);
  EXPECT_EQ(fnv1a(high), h);
}

}  // namespace
}  // namespace evo::algorithms
