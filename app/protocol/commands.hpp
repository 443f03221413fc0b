#pragma once
// Commands host -> firmware: decoding, range checks and their effect on the settings, in one
// function that never touches the settings in use. The caller stores the result and only then
// makes it current, so a refused command or a failed store changes nothing.
#include <cstddef>
#include <cstdint>

#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"

namespace dss::protocol {

// SET_TIME accepts 2000-01-01T00:00:00Z <= t < 2100-01-01T00:00:00Z.
inline constexpr std::int64_t kMinTimeUtcUs = 946684800LL * 1000000LL;
inline constexpr std::int64_t kMaxTimeUtcUs = 4102444800LL * 1000000LL;

struct CommandOutcome {
  NakReason reason = NakReason::kNone;  // kNone: accepted
  std::uint8_t field = 0xFF;            // failing field for kOutOfRange / kNotFinite
  bool settings_changed = false;        // `next` differs in content and must be stored
  bool time_set = false;                // SET_TIME accepted: `t_utc_us` is the host's time
  std::int64_t t_utc_us = 0;
  bool send_settings = false;           // GET_SETTINGS: reply with a SETTINGS message
};

// True for ids in the command range (0x10-0x1F), known or not.
constexpr bool is_command_id(std::uint8_t id) { return id >= 0x10u && id <= 0x1Fu; }

struct CovUploadStaging;  // calibration_cov_link.hpp

// Decodes and checks `frame` against `current`. On acceptance `next` holds the settings the
// command asks for; on refusal `next` is untouched. `staging` carries a SET_CALIBRATION_COV
// upload from its first part to its second (any other command discards it).
CommandOutcome apply_command(const Frame& frame, const Settings& current, CovUploadStaging& staging,
                             Settings& next);
// One command with no upload in progress.
CommandOutcome apply_command(const Frame& frame, const Settings& current, Settings& next);

// Payload encoders for the host side (return the size, 0 if `capacity` is too small).
std::size_t encode_set_time(std::int64_t t_utc_us, std::uint8_t* out, std::size_t capacity);

template <class Group>
std::size_t encode_group(const Group& g, std::uint8_t* out, std::size_t capacity) {
  Group copy = g;
  ByteWriter w(out, capacity);
  FieldWriter fw(w);
  visit_fields(copy, fw);
  return w.ok() ? w.size() : 0;
}

}  // namespace dss::protocol
