#pragma once
// Parser for the IERS/NIST `leap-seconds.list` text format (as shipped by tzdata): lines
// "<NTP seconds> <TAI-UTC>  # comment", comment lines starting with '#', and the expiry line
// "#@ <NTP seconds>". No I/O and no heap: the caller supplies the text (the host reads it).
#include <string_view>

#include "astro/time_scales.hpp"
#include "core/status.hpp"

namespace dss::astro {

// NTP epoch (1900-01-01) to POSIX epoch (1970-01-01), in seconds.
inline constexpr std::int64_t kNtpMinusPosixS = 2208988800LL;

struct LeapSecondsParseResult {
  Status status = Status::kOk;
  int error_line = 0;  // 1-based line of the first malformed line (when status != kOk)
  int entries = 0;
};

// Parses `text` into `table` (left untouched on failure).
LeapSecondsParseResult parse_leap_seconds_list(std::string_view text, LeapSecondTable& table);

}  // namespace dss::astro
