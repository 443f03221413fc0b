#pragma once
// Byte-at-a-time parser for the Tuff Tilt Digital ("D801") reply lines (wire format in
// d801_wire.hpp). Pure: no HAL, no heap, one fixed line buffer, explicit states; strict decimal
// parsing of its own (no strtod: locale-free and allocation-free on newlib). Every line is
// classified and counted; after an overlong or binary line it skips to the next line feed and
// resynchronises by itself.
//
//   kLine    collecting a line (CR is dropped, LF ends it)
//   kDiscard an overlong line: skipping to the next LF
#include <array>
#include <cstddef>
#include <cstdint>

#include "tufftilt/d801_wire.hpp"

namespace dss::tufftilt {

enum class D801Format : std::uint8_t { kSim, kXdr };

struct D801Reading {
  double x_deg = 0.0;
  double y_deg = 0.0;
  double temp_c = 0.0;
  D801Format format = D801Format::kSim;
  std::array<char, wire::kMaxSerial + 1> serial{};  // NUL-terminated
};

enum class D801Event : std::uint8_t {
  kNone,            // byte consumed, no line complete (or an empty line)
  kReading,         // a valid reading is in reading()
  kErrorReply,      // an "ERR ..." line; its text is in error_text()
  kEcho,            // an echoed command line ("*9900XY")
  kChecksumError,   // XDR line whose checksum does not match
  kFormatError,     // starts like a reply but does not parse
  kOutOfRange,      // parses, but beyond ±50° or an implausible temperature
  kOverlong,        // more than kMaxLine characters
  kGarbage,         // anything else (binary noise, wrong baud)
};

struct D801Counters {
  std::uint32_t bytes = 0;
  std::uint32_t lines = 0;
  std::uint32_t readings = 0;
  std::uint32_t error_replies = 0;
  std::uint32_t echoes = 0;
  std::uint32_t checksum_errors = 0;
  std::uint32_t format_errors = 0;
  std::uint32_t out_of_range = 0;
  std::uint32_t overlong = 0;
  std::uint32_t garbage_lines = 0;
};

class D801Parser {
 public:
  D801Event push(std::uint8_t byte);
  const D801Reading& reading() const { return reading_; }
  const char* error_text() const { return error_text_.data(); }
  const D801Counters& counters() const { return counters_; }
  void reset() { state_ = State::kLine, len_ = 0; }

  // Classifies one complete line (without CR LF); what push() does at each LF.
  D801Event parse_line(const char* line, std::size_t len);

 private:
  enum class State : std::uint8_t { kLine, kDiscard };
  D801Event parse_sim(const char* s, std::size_t n);
  D801Event parse_xdr(const char* s, std::size_t n);
  D801Event accept(double x, double y, double t, D801Format f, const char* sn, std::size_t sn_len);

  State state_ = State::kLine;
  std::array<char, wire::kMaxLine> line_{};
  std::size_t len_ = 0;
  D801Reading reading_{};
  std::array<char, wire::kMaxLine + 1> error_text_{};
  D801Counters counters_{};
};

// NMEA checksum: XOR of the bytes.
std::uint8_t nmea_checksum(const char* s, std::size_t n);

// Parses a strict decimal "[+-]digits[.digits]" (at most 15 significant digits) of exactly n
// characters; false on anything else.
bool parse_decimal(const char* s, std::size_t n, double& out);

// Builds "*<target><source><cmd>\r\n" into out (NUL-terminated); returns its length without the
// NUL, 0 when it does not fit.
std::size_t format_command(const char* target, const char* source, const char* cmd, char* out,
                           std::size_t cap);

}  // namespace dss::tufftilt
