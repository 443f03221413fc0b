#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "protocol/crc32c.hpp"

using namespace dss::protocol;

TEST(Crc32c, CheckValueOfTheStandard) {
  const char* s = "123456789";
  EXPECT_EQ(crc32c(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)), 0xE3069283u);
}

// RFC 3720 (iSCSI) appendix B.4 test vectors.
TEST(Crc32c, Rfc3720Vectors) {
  std::array<std::uint8_t, 32> b{};
  EXPECT_EQ(crc32c(b.data(), b.size()), 0x8A9136AAu);
  b.fill(0xFF);
  EXPECT_EQ(crc32c(b.data(), b.size()), 0x62A8AB43u);
  for (int i = 0; i < 32; ++i) b[i] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(crc32c(b.data(), b.size()), 0x46DD794Eu);
  for (int i = 0; i < 32; ++i) b[i] = static_cast<std::uint8_t>(31 - i);
  EXPECT_EQ(crc32c(b.data(), b.size()), 0x113FDB5Cu);
}

TEST(Crc32c, IncrementalEqualsOneShot) {
  const char* s = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(s);
  std::uint32_t st = crc32c_update(kCrc32cInit, p, 4);
  st = crc32c_update(st, p + 4, 5);
  EXPECT_EQ(crc32c_final(st), 0xE3069283u);
  EXPECT_EQ(crc32c(p, 0), 0x00000000u);
}
