#pragma once
// NMEA 0183 sentences from a FIX message (docs/nmea.md): GGA, GST, RMC and ZDA, each with its
// XOR checksum and the configured talker. One encoder for the firmware's NMEA UART and for
// `dss decode --nmea`; it writes into a caller's buffer, allocates nothing and never uses printf.
#include <cstddef>
#include <cstdint>

#include "protocol/messages.hpp"
#include "protocol/settings.hpp"

namespace dss::protocol::nmea {

enum class Sentence : std::uint8_t { kGga = 0, kGst = 1, kRmc = 2, kZda = 3 };

// Bit of a sentence in NmeaSettings::sentences.
constexpr std::uint8_t mask_of(Sentence s) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(s)); }
inline constexpr std::uint8_t kAllSentences = 0x0F;

// Order of the sentences of one fix: RMC first, so gpsd has the date before GST.
inline constexpr Sentence kSentenceOrder[4] = {Sentence::kRmc, Sentence::kGga, Sentence::kGst,
                                               Sentence::kZda};

// NMEA 0183's limit: 82 characters from '$' to the closing "\r\n".
inline constexpr std::size_t kMaxSentenceChars = 82;

// HDOP = sigma_geo / kUereM (sigma_geo = DRMS = HDOP * UERE): 9.5 m is the 1-sigma equivalent of
// gpsd's 19 m (95 %) no-DGPS UERE, so gpsd's eph (HDOP * 19 m) comes out as 2 sigma_geo.
inline constexpr double kUereM = 9.5;

// A fix reports a position when it is valid and neither stale nor moving (FIX flags).
bool reports_position(const FixMessage& fix);

// HDOP for GGA (2 decimals, within [0.01, 99.99]).
double hdop_from_sigma_geo(double sigma_geo_m);

// NMEA checksum: XOR of the characters between '$' and '*' (`body` excludes both).
std::uint8_t checksum(const char* body, std::size_t n);

// One sentence ("$...*hh\r\n", not NUL-terminated) into `out`; returns its length, 0 when it
// does not fit. `talker` is two characters.
std::size_t encode_sentence(Sentence s, const FixMessage& fix, const char talker[2], char* out,
                            std::size_t capacity);

// Calls `emit(const char* text, std::size_t n)` for each sentence `settings` enables, in
// kSentenceOrder. Returns the number of sentences emitted.
template <class Emit>
int for_each_sentence(const FixMessage& fix, const NmeaSettings& settings, Emit&& emit) {
  const char talker[2] = {static_cast<char>(settings.talker[0]), static_cast<char>(settings.talker[1])};
  int count = 0;
  for (Sentence s : kSentenceOrder) {
    if (!(settings.sentences & mask_of(s))) continue;
    char buf[kMaxSentenceChars];
    const std::size_t n = encode_sentence(s, fix, talker, buf, sizeof buf);
    if (n == 0) continue;
    emit(static_cast<const char*>(buf), n);
    ++count;
  }
  return count;
}

}  // namespace dss::protocol::nmea
