#pragma once
// Reads a leap-second table in the IERS `leap-seconds.list` format (tzdata ships one as
// /usr/share/zoneinfo/leap-seconds.list) into an astro::LeapSecondTable.
#include <string>

#include "astro/time_scales.hpp"

namespace dss::host {

// On failure `out` is untouched and `error` names the file and the line.
bool load_leap_seconds_file(const std::string& path, astro::LeapSecondTable& out, std::string& error);

}  // namespace dss::host
