// Tuff Tilt ("D801") line parser. The XDR lines and their checksums are the maker's published
// examples (manual B-06-1006), not produced by our own encoder.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "tufftilt/d801_parser.hpp"

namespace dss::tufftilt {
namespace {

std::vector<D801Event> feed(D801Parser& p, const std::string& s) {
  std::vector<D801Event> ev;
  for (char c : s) {
    const D801Event e = p.push(static_cast<std::uint8_t>(c));
    if (e != D801Event::kNone) ev.push_back(e);
  }
  return ev;
}

TEST(D801Parser, PublishedXdrExamplesParseWithTheirChecksums) {
  struct Ex { const char* line; double y, x, t; };
  const Ex ex[] = {
      {"$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*57", -0.920, -0.210, 30.045},
      {"$YXXDR,A,000.034,D,N,A,-00.625,D,E,C,021.651,C,T-N0000*47", 0.034, -0.625, 21.651},
      {"$YXXDR,A,000.034,D,N,A,-00.624,D,E,C,021.675,C,T-N0000*40", 0.034, -0.624, 21.675},
      {"$YXXDR,A,000.034,D,N,A,-00.624,D,E,C,021.686,C,T-N0000*4C", 0.034, -0.624, 21.686},
      {"$YXXDR,A,000.034,D,N,A,-00.625,D,E,C,021.707,C,T-N0000*45", 0.034, -0.625, 21.707},
  };
  for (const Ex& e : ex) {
    D801Parser p;
    ASSERT_EQ(feed(p, std::string(e.line) + "\r\n"), std::vector<D801Event>{D801Event::kReading}) << e.line;
    EXPECT_DOUBLE_EQ(p.reading().x_deg, e.x);  // XDR sends Y (north) first
    EXPECT_DOUBLE_EQ(p.reading().y_deg, e.y);
    EXPECT_DOUBLE_EQ(p.reading().temp_c, e.t);
    EXPECT_EQ(p.reading().format, D801Format::kXdr);
  }
}

TEST(D801Parser, PublishedSimExamplesParse) {
  D801Parser p;
  ASSERT_EQ(feed(p, "$-00.920,-00.210,030.045,N1212\r\n"), std::vector<D801Event>{D801Event::kReading});
  EXPECT_DOUBLE_EQ(p.reading().x_deg, -0.920);
  EXPECT_DOUBLE_EQ(p.reading().y_deg, -0.210);
  EXPECT_DOUBLE_EQ(p.reading().temp_c, 30.045);
  EXPECT_STREQ(p.reading().serial.data(), "N1212");
  ASSERT_EQ(feed(p, "$000.699,-01.022,025.116,N1028\r\n"), std::vector<D801Event>{D801Event::kReading});
  EXPECT_DOUBLE_EQ(p.reading().x_deg, 0.699);
  EXPECT_STREQ(p.reading().serial.data(), "N1028");
}

TEST(D801Parser, MicroradianUnitsAreConverted) {
  std::string body = "YXXDR,A,1000.0,M,N,A,-2000.0,M,E,C,020.000,C,T-N1";
  char hh[3];
  std::snprintf(hh, sizeof hh, "%02X", nmea_checksum(body.data(), body.size()));
  D801Parser p;
  ASSERT_EQ(feed(p, "$" + body + "*" + hh + "\r\n"), std::vector<D801Event>{D801Event::kReading});
  EXPECT_NEAR(p.reading().y_deg, 1000e-6 * 180.0 / 3.141592653589793, 1e-15);
  EXPECT_NEAR(p.reading().x_deg, -2000e-6 * 180.0 / 3.141592653589793, 1e-15);
}

TEST(D801Parser, EveryFailureIsClassifiedAndCounted) {
  struct Case { const char* line; D801Event e; };
  const Case cases[] = {
      {"$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*58", D801Event::kChecksumError},
      {"$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212", D801Event::kFormatError},
      {"$-00.920,-00.210,030.045", D801Event::kFormatError},
      {"$-00.920,-00..210,030.045,N1", D801Event::kFormatError},
      {"$-00.920,,030.045,N1", D801Event::kFormatError},
      {"$-0.920,-00.210,030.045,N1", D801Event::kFormatError},
      {"$-00.920,-00.210,030.0450,N1", D801Event::kFormatError},
      {"$050.001,000.000,020.000,N1", D801Event::kOutOfRange},
      {"$000.000,-50.001,020.000,N1", D801Event::kOutOfRange},
      {"$000.000,000.000,130.000,N1", D801Event::kOutOfRange},
      {"ERR XY-SO BAD PARAMETER", D801Event::kErrorReply},
      {"*9900XY", D801Event::kEcho},
      {"hello", D801Event::kGarbage},
      {"\x01\x7f\xff", D801Event::kGarbage},
  };
  for (const Case& c : cases) {
    D801Parser p;
    const auto ev = feed(p, std::string(c.line) + "\r\n");
    ASSERT_EQ(ev.size(), 1u) << c.line;
    EXPECT_EQ(ev[0], c.e) << c.line;
    EXPECT_EQ(p.counters().readings, 0u) << c.line;
    // And it resynchronises: the next good line parses.
    EXPECT_EQ(feed(p, "$001.000,002.000,020.000,N1\r\n"), std::vector<D801Event>{D801Event::kReading});
  }
  D801Parser p;
  feed(p, "ERR XY-SO BAD PARAMETER\r\n");
  EXPECT_STREQ(p.error_text(), "ERR XY-SO BAD PARAMETER");
  EXPECT_EQ(p.counters().error_replies, 1u);
}

TEST(D801Parser, XdrWithAGoodChecksumButBadFieldsIsAFormatError) {
  for (std::string body : {"YXXDR,A,-00.9x0,D,N,A,-00.210,D,E,C,030.045,C,T-N1212",
                           "YXXDR,A,-00.920,X,N,A,-00.210,D,E,C,030.045,C,T-N1212",
                           "YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,N1212",
                           "YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C",
                           // a digit dropped from each of two fields: the XOR checksum still holds
                           "YXXDR,A,-00.920,D,N,A,-0.210,D,E,C,030.45,C,T-N1212",
                           "YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,30.045,C,T-N1212"}) {
    char hh[3];
    std::snprintf(hh, sizeof hh, "%02X", nmea_checksum(body.data(), body.size()));
    D801Parser p;
    EXPECT_EQ(feed(p, "$" + body + "*" + hh + "\r\n"), std::vector<D801Event>{D801Event::kFormatError}) << body;
  }
}

// The protocol's own limit, stated so nobody relies on more: the NMEA XOR checksum detects every
// single-byte error but not two flips of the same bit in one line.
TEST(D801Parser, XorChecksumLimit) {
  std::string line = "$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*57\r\n";
  for (std::size_t i = 1; i < line.size() - 5; ++i) {  // every single flip is caught
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = line;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      D801Parser p;
      const auto ev = feed(p, bad);
      EXPECT_EQ(p.counters().readings, 0u) << i << " " << bit;
    }
  }
  std::string twice = line;
  twice[13] ^= 0x01;  // -00.920 -> -00.830: '9' -> '8' and '2' -> '3'
  twice[14] ^= 0x01;
  D801Parser p;
  ASSERT_EQ(feed(p, twice), std::vector<D801Event>{D801Event::kReading});
  EXPECT_DOUBLE_EQ(p.reading().y_deg, -0.830);
}

TEST(D801Parser, ExactRangeLimitsAreAccepted) {
  D801Parser p;
  EXPECT_EQ(feed(p, "$050.000,-50.000,020.000,N1\r\n"), std::vector<D801Event>{D801Event::kReading});
}

TEST(D801Parser, OverlongLineIsDroppedUntilTheNextLineFeed) {
  D801Parser p;
  const auto ev = feed(p, std::string(300, 'A') + "\r\n$001.000,002.000,020.000,N1\r\n");
  ASSERT_EQ(ev, (std::vector<D801Event>{D801Event::kOverlong, D801Event::kReading}));
  EXPECT_EQ(p.counters().overlong, 1u);
}

TEST(D801Parser, NoiseBeforeADollarOnTheSameLineIsDroppedAndTheReplyKept) {
  D801Parser p;
  const auto ev = feed(p, "\x13\x9a\x55$001.000,002.000,020.000,N1\r\n");
  ASSERT_EQ(ev, (std::vector<D801Event>{D801Event::kGarbage, D801Event::kReading}));
}

TEST(D801Decimal, StrictGrammar) {
  double v = 0;
  EXPECT_TRUE(parse_decimal("-00.920", 7, v));
  EXPECT_DOUBLE_EQ(v, -0.92);
  EXPECT_TRUE(parse_decimal("+5", 2, v));
  EXPECT_DOUBLE_EQ(v, 5.0);
  EXPECT_TRUE(parse_decimal(".5", 2, v));
  EXPECT_DOUBLE_EQ(v, 0.5);
  for (const char* bad : {"", "-", ".", "1.2.3", "1e3", " 1", "0x1", "1234567890123456"})
    EXPECT_FALSE(parse_decimal(bad, std::strlen(bad), v)) << bad;
}

TEST(D801Command, Format) {
  char buf[32];
  const std::size_t n = format_command("99", "00", "XY", buf, sizeof buf);
  EXPECT_EQ(std::string(buf, n), "*9900XY\r\n");
  EXPECT_EQ(format_command("99", "00", "XYC-OFF-AND-A-LONG-TAIL-BEYOND", buf, 16), 0u);
}

}  // namespace
}  // namespace dss::tufftilt
