// Base64: the RFC 4648 test vectors, round trips of every length, and rejection of non-base64.
#include "c2c/core/base64.h"

#include <gtest/gtest.h>

namespace c2c {
namespace {

TEST(Base64, Rfc4648Vectors) {
  const std::pair<std::string, std::string> v[] = {{"", ""},
                                                   {"f", "Zg=="},
                                                   {"fo", "Zm8="},
                                                   {"foo", "Zm9v"},
                                                   {"foob", "Zm9vYg=="},
                                                   {"fooba", "Zm9vYmE="},
                                                   {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : v) {
    EXPECT_EQ(base64_encode(plain.data(), plain.size()), coded);
    const auto back = base64_decode(coded);
    ASSERT_TRUE(back);
    EXPECT_EQ(std::string(back->begin(), back->end()), plain);
  }
}

TEST(Base64, TypedRoundTripAndRejects) {
  for (int n = 0; n < 20; ++n) {
    std::vector<float> f;
    for (int i = 0; i < n; ++i) f.push_back(0.1f * i - 1);
    EXPECT_EQ(values_of_base64<float>(base64_of(f)), f);
  }
  EXPECT_FALSE(base64_decode("Zm9"));             // not a multiple of 4
  EXPECT_FALSE(base64_decode("Zm9v!A=="));        // not in the alphabet
  EXPECT_FALSE(base64_decode("Zg==Zg=="));        // padding inside
  EXPECT_FALSE(values_of_base64<float>("Zm9v"));  // 3 bytes: not a whole float
}

}  // namespace
}  // namespace c2c
