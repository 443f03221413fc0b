#pragma once
// Every driver counter into the STATUS message's sensor blocks, in the order of health_names.hpp.
#include "firmware/health_names.hpp"
#include "protocol/messages.hpp"
#include "st16rt/st16rt_driver.hpp"
#include "tufftilt/d801_driver.hpp"

namespace dss::firmware {

// The STATUS sensor blocks hold at most kMaxSensorCounters each; both tables are full, which is
// why the NMEA counters live in SuperloopCounters and not in STATUS (docs/nmea.md).
static_assert(kTrackerCounterNames.size() <= protocol::kMaxSensorCounters);
static_assert(kInclinometerCounterNames.size() <= protocol::kMaxSensorCounters);

inline void fill_tracker_counters(const st16rt::St16Counters& c, protocol::SensorHealth& h) {
  const std::uint32_t v[kTrackerCounterNames.size()] = {
      c.requests,     c.results,     c.lost,          c.retries,         c.timeouts,
      c.naks,         c.stale_replies, c.misaddressed, c.fragment_errors, c.bad_results,
      c.write_errors, c.read_errors, c.disconnects,   c.link.bytes,      c.link.frames,
      c.link.crc_errors, c.link.runts, c.link.overlong, c.link.framing_errors, c.link.garbage_bytes};
  h.n_counters = static_cast<std::uint8_t>(kTrackerCounterNames.size());
  for (std::size_t i = 0; i < kTrackerCounterNames.size(); ++i) h.counters[i] = v[i];
}

inline void fill_inclinometer_counters(const tufftilt::D801DriverCounters& c,
                                       protocol::SensorHealth& h) {
  const std::uint32_t v[kInclinometerCounterNames.size()] = {
      c.requests,      c.readings,        c.lost,           c.retries,          c.timeouts,
      c.rejected_replies, c.unsolicited,  c.startups,       c.write_errors,     c.read_errors,
      c.disconnects,   c.line.bytes,      c.line.lines,     c.line.error_replies, c.line.echoes,
      c.line.checksum_errors, c.line.format_errors, c.line.out_of_range, c.line.overlong,
      c.line.garbage_lines};
  h.n_counters = static_cast<std::uint8_t>(kInclinometerCounterNames.size());
  for (std::size_t i = 0; i < kInclinometerCounterNames.size(); ++i) h.counters[i] = v[i];
}

}  // namespace dss::firmware
