#pragma once
// Names and order of the driver counters carried in STATUS (PROTOCOL.md 0x02): the firmware
// fills the arrays in this order (health.hpp), the host decoder names them with these.
#include <array>

#include "protocol/messages.hpp"

namespace dss::firmware {

inline constexpr std::array<const char*, 20> kTrackerCounterNames = {
    "requests",     "results",        "lost",           "retries",        "timeouts",
    "naks",         "stale_replies",  "misaddressed",   "fragment_errors", "bad_results",
    "write_errors", "read_errors",    "disconnects",    "link_bytes",     "link_frames",
    "link_crc_errors", "link_runts",  "link_overlong",  "link_framing_errors", "link_garbage_bytes"};

inline constexpr std::array<const char*, 20> kInclinometerCounterNames = {
    "requests",       "readings",        "lost",          "retries",      "timeouts",
    "rejected_replies", "unsolicited",   "startups",      "write_errors", "read_errors",
    "disconnects",    "line_bytes",      "line_lines",    "line_error_replies", "line_echoes",
    "line_checksum_errors", "line_format_errors", "line_out_of_range", "line_overlong",
    "line_garbage_lines"};

// STATUS carries at most kMaxSensorCounters per sensor.
static_assert(kTrackerCounterNames.size() <= protocol::kMaxSensorCounters);
static_assert(kInclinometerCounterNames.size() <= protocol::kMaxSensorCounters);

}  // namespace dss::firmware
