#include "services/base/content_hash.h"

#include <gtest/gtest.h>

namespace seek {
namespace {

TEST(ContentHash, Sha256OfKnownInput) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(ContentHash, CanonicalAndSensitive) {
  auto hash = [](double a, double b) {
    ContentHasher h;
    h.add(a).add(b);
    return h.finish();
  };
  EXPECT_EQ(hash(0.0, 1.0), hash(-0.0, 1.0));
  EXPECT_NE(hash(0.0, 1.0), hash(1.0, 0.0));
  EXPECT_NE(hash(1.0, 0.1), hash(1.0, 0.1 + 1e-17 + 2e-17));
  EXPECT_EQ(hash(1.0, 2.0).size(), 16u);
}

TEST(ContentHash, StringsAreLengthPrefixed) {
  ContentHasher a;
  a.add(std::string_view("ab")).add(std::string_view("c"));
  ContentHasher b;
  b.add(std::string_view("a")).add(std::string_view("bc"));
  EXPECT_NE(a.finish(), b.finish());
}

}  // namespace
}  // namespace seek
