#pragma once
// Host side of the frame protocol: a byte stream of frames (app/protocol/PROTOCOL.md) to JSON
// lines. FIX becomes the fix line of docs/file-formats.md with "type": "fix"; STATUS a "type": "status"
// line; ACK, NAK and SETTINGS "ack", "nak" and "settings" lines. Bad frames and unknown ids are
// counted, and each is reported through the error callback with its byte offset: "bad frame: …",
// "bad FIX payload", "implausible FIX: …", "stream ended inside a frame …".
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"

namespace dss::host {

// ISO 8601 UTC with Z: milliseconds when the microseconds are a whole number of them, else µs.
std::string format_utc_us(std::int64_t t_utc_us);

// Why a FIX that says valid cannot be (non-finite or out-of-range position or covariance), or
// nullptr. Such a frame passed its CRC, so the sender wrote it: it is shown invalid, not dropped.
const char* implausible_fix(const protocol::FixMessage& m);

nlohmann::ordered_json fix_to_json(const protocol::FixMessage& m, std::uint16_t sequence);
// Adds an INTEGRITY message's fields ("integrity", "n_excluded", "protection_level_m", the true
// "n_stars") to the fix line it names.
void merge_integrity(nlohmann::ordered_json& j, const protocol::IntegrityMessage& m);
nlohmann::ordered_json status_to_json(const protocol::StatusMessage& m, std::uint16_t sequence);
// The firmware source file whose id (lib/core/dss_assert.hpp) is `file_id`, or "" when unknown.
std::string firmware_source_name(std::uint32_t file_id);
nlohmann::ordered_json settings_to_json(const protocol::Settings& s);

struct DecodeCounts {
  std::uint64_t fixes = 0, statuses = 0, acks = 0, naks = 0, settings = 0, integrity = 0, faults = 0;
  std::uint64_t calibration_cov = 0;  // parts of the covariance read-back (two per GET_SETTINGS)
  std::uint64_t unknown_ids = 0;    // good frames whose id this decoder does not know (skipped)
  std::uint64_t bad_payloads = 0;   // good frames of a known id with a payload of the wrong size
  std::uint64_t implausible_fixes = 0;  // FIX frames flagged valid whose values cannot be (shown invalid)
  std::uint64_t unterminated = 0;   // the stream ended inside a frame (finish())
};

class FrameStreamDecoder {
 public:
  using LineFn = std::function<void(const nlohmann::ordered_json&)>;
  using ErrorFn = std::function<void(std::uint64_t byte_offset, const std::string& what)>;

  FrameStreamDecoder(LineFn on_line, ErrorFn on_error)
      : on_line_(std::move(on_line)), on_error_(std::move(on_error)) {}

  // Called with every FIX as the fix line shows it (an implausible one with bit 0 cleared),
  // before the line itself; for bridges that re-encode fixes (dss decode --nmea).
  std::function<void(const protocol::FixMessage&)> on_fix;

  void push(const std::uint8_t* data, std::size_t n);
  // End of the stream: bytes after the last 0x00 are a frame cut short; counted and reported.
  void finish();

  const DecodeCounts& counts() const { return counts_; }
  const protocol::FrameCounters& frame_counters() const { return rx_.counters(); }
  std::uint64_t bad_frames() const {
    return rx_.counters().bad_total() + counts_.bad_payloads + counts_.unterminated;
  }

 private:
  void handle(const protocol::Frame& f);
  void flush_fix();
  std::optional<nlohmann::ordered_json> pending_fix_;  // waits for its INTEGRITY message
  std::uint16_t pending_seq_ = 0;
  protocol::FrameReceiver rx_;
  LineFn on_line_;
  ErrorFn on_error_;
  DecodeCounts counts_;
  std::uint64_t offset_ = 0;
  std::uint64_t since_delimiter_ = 0;  // bytes pushed after the last 0x00
};

}  // namespace dss::host
