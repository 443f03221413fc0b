#pragma once
// Messages of the frame protocol (layouts in PROTOCOL.md beside this file). 0x01 FIX is fixed by
// app/protocol/PROTOCOL.md; the rest are the project's. Every encoder writes into a caller's buffer and
// returns the payload size (0 if it does not fit); every decoder checks the exact length and
// leaves its output untouched on failure.
#include <cstddef>
#include <cstdint>

namespace dss::protocol {

// Firmware -> host.
inline constexpr std::uint8_t kMsgFix = 0x01;
inline constexpr std::uint8_t kMsgStatus = 0x02;
inline constexpr std::uint8_t kMsgAck = 0x03;
inline constexpr std::uint8_t kMsgNak = 0x04;
inline constexpr std::uint8_t kMsgSettings = 0x05;
inline constexpr std::uint8_t kMsgIntegrity = 0x06;
inline constexpr std::uint8_t kMsgFault = 0x07;
inline constexpr std::uint8_t kMsgCalibrationCov = 0x08;  // a part of the covariance read-back
// Host -> firmware.
inline constexpr std::uint8_t kCmdSetTime = 0x10;
inline constexpr std::uint8_t kCmdSetEop = 0x11;
inline constexpr std::uint8_t kCmdSetAtmosphere = 0x12;
inline constexpr std::uint8_t kCmdSetCalibration = 0x13;
inline constexpr std::uint8_t kCmdSetBatch = 0x14;
inline constexpr std::uint8_t kCmdSetNoise = 0x15;
inline constexpr std::uint8_t kCmdSetMount = 0x16;
inline constexpr std::uint8_t kCmdSetLimits = 0x17;
inline constexpr std::uint8_t kCmdSetDeflection = 0x18;
inline constexpr std::uint8_t kCmdSetIntegrity = 0x19;
inline constexpr std::uint8_t kCmdSetNmea = 0x1A;
inline constexpr std::uint8_t kCmdSetBody = 0x1C;
inline constexpr std::uint8_t kCmdSetCalibrationCov = 0x1D;
inline constexpr std::uint8_t kCmdGetSettings = 0x1E;
inline constexpr std::uint8_t kCmdResetSettings = 0x1F;

// FIX flags (app/protocol/PROTOCOL.md).
inline constexpr std::uint16_t kFixValid = 1u << 0;
inline constexpr std::uint16_t kFixOutliersRejected = 1u << 1;  // stars excluded (integrity)
inline constexpr std::uint16_t kFixDefaultCalibration = 1u << 2;
inline constexpr std::uint16_t kFixIllConditioned = 1u << 3;
inline constexpr std::uint16_t kFixStale = 1u << 4;
inline constexpr std::uint16_t kFixMoving = 1u << 5;
inline constexpr std::uint16_t kFixIntegrityFailed = 1u << 6;  // then bit 0 is clear

inline constexpr std::size_t kFixPayloadSize = 48;

struct FixMessage {
  std::int64_t t_utc_us = 0;  // µs since 1970-01-01T00:00:00Z (POSIX)
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  float cov_nn_m2 = 0.0f;
  float cov_ne_m2 = 0.0f;
  float cov_ee_m2 = 0.0f;
  float sigma_geo_m = 0.0f;
  float rms_residual_arcsec = 0.0f;
  std::uint8_t n_stars = 0;
  std::uint8_t n_frames = 0;
  std::uint16_t flags = 0;
};

std::size_t encode_fix(const FixMessage& m, std::uint8_t* out, std::size_t capacity);
bool decode_fix(const std::uint8_t* payload, std::size_t n, FixMessage& out);

// The integrity of one FIX (docs/integrity.md), sent right after it.
inline constexpr std::size_t kIntegrityPayloadSize = 16;
inline constexpr std::uint8_t kIntegrityPlAvailable = 1u << 0;

struct IntegrityMessage {
  std::uint16_t fix_sequence = 0;    // the sequence number of the FIX it belongs to
  std::uint8_t state = 0;            // fix::Integrity
  std::uint8_t flags = 0;            // bit 0: protection level available
  std::uint16_t n_stars = 0;         // true count (FIX n_stars clamps at 255)
  std::uint16_t n_excluded = 0;      // stars excluded (and stars of refused frames of a pool)
  std::uint16_t n_frames = 0;
  std::uint16_t reserved = 0;
  float protection_level_m = 0.0f;   // horizontal, at the configured integrity risk
};

std::size_t encode_integrity(const IntegrityMessage& m, std::uint8_t* out, std::size_t capacity);
bool decode_integrity(const std::uint8_t* payload, std::size_t n, IntegrityMessage& out);

// A failed DSS_ASSERT (lib/core/dss_assert.hpp): sent when it fails and then with every STATUS
// until the watchdog resets the board.
inline constexpr std::size_t kFaultPayloadSize = 18;
struct FaultMessage {
  std::uint32_t assert_count = 0;  // failed asserts since boot
  std::uint32_t file_id = 0;       // FNV-1a of the source file's name (dss decode names it)
  std::uint16_t line = 0;
  std::int32_t value = 0;          // the value given to DSS_ASSERT (0: none)
  std::uint32_t uptime_ms = 0;     // when it failed
};

std::size_t encode_fault(const FaultMessage& m, std::uint8_t* out, std::size_t capacity);
bool decode_fault(const std::uint8_t* payload, std::size_t n, FaultMessage& out);

// Sensor link state as the firmware sees it.
enum class SensorState : std::uint8_t {
  kNoData = 0,  // never heard from since boot
  kOk = 1,      // data arriving within its timeout
  kStale = 2,   // was heard, nothing valid within the timeout (unplugged, stalled)
  kError = 3,   // replies arrive but are refused (errors, CRC failures) persistently
};
const char* to_string(SensorState s);

// Where the last error came from.
enum class ErrorSource : std::uint8_t {
  kNone = 0,
  kTracker = 1,
  kInclinometer = 2,
  kCommandLink = 3,
  kSolver = 4,
  kStorage = 5,
  kAssert = 6,  // a DSS_ASSERT failed: code 0, the FAULT message has where
};
const char* to_string(ErrorSource s);

// STATUS flags.
inline constexpr std::uint16_t kStatusTimeSet = 1u << 0;
inline constexpr std::uint16_t kStatusDefaultCalibration = 1u << 1;
inline constexpr std::uint16_t kStatusSettingsFromStorage = 1u << 2;
inline constexpr std::uint16_t kStatusStorageFault = 1u << 3;
inline constexpr std::uint16_t kStatusMoving = 1u << 4;
inline constexpr std::uint16_t kStatusSettling = 1u << 5;
inline constexpr std::uint16_t kStatusSlotRecovered = 1u << 6;  // a torn or corrupt slot was skipped at boot
inline constexpr std::uint16_t kStatusFaulted = 1u << 7;  // a DSS_ASSERT failed: safe state until the watchdog resets

inline constexpr std::size_t kMaxSensorCounters = 20;

struct SensorHealth {
  SensorState state = SensorState::kNoData;
  std::uint8_t n_counters = 0;
  std::uint32_t counters[kMaxSensorCounters] = {};
};

struct StatusMessage {
  std::uint64_t uptime_us = 0;
  std::int64_t t_utc_us = 0;        // meaningful when kStatusTimeSet
  std::uint32_t settings_sequence = 0;  // of the stored record in use (0: defaults, never saved)
  std::uint32_t settings_crc = 0;       // CRC-32C of the settings in use (write_settings bytes)
  std::uint16_t flags = 0;
  std::uint8_t last_error_source = 0;   // ErrorSource
  std::uint8_t last_error_code = 0;     // the source's own code (see PROTOCOL.md)
  std::uint32_t last_error_uptime_ms = 0;
  std::uint32_t loop_count = 0;
  std::uint32_t loop_max_us = 0;
  std::uint32_t fixes_sent = 0;
  std::uint32_t fixes_invalid = 0;
  std::uint32_t fixes_held = 0;
  std::uint32_t fixes_stale = 0;
  std::uint32_t outliers_rejected = 0;
  std::uint32_t commands_ok = 0;
  std::uint32_t commands_nak = 0;
  std::uint32_t link_bad_frames = 0;
  std::uint32_t link_tx_dropped = 0;   // frames not sent because the UART queue was full
  std::uint32_t stack_free_bytes = 0;
  SensorHealth tracker;
  SensorHealth inclinometer;
  // The first failed DSS_ASSERT since boot (after the health blocks; absent in older STATUS).
  std::uint32_t assert_count = 0;
  std::uint32_t assert_file_id = 0;
  std::uint16_t assert_line = 0;
  std::int32_t assert_value = 0;
};

std::size_t encode_status(const StatusMessage& m, std::uint8_t* out, std::size_t capacity);
bool decode_status(const std::uint8_t* payload, std::size_t n, StatusMessage& out);

// Why a command was refused.
enum class NakReason : std::uint8_t {
  kNone = 0,
  kBadCrc = 1,          // frame failed its CRC (id and sequence echoed as received, unverified)
  kBadFraming = 2,      // COBS error, too long or too short
  kBadVersion = 3,      // protocol version not 1
  kUnknownCommand = 4,  // message id not a command
  kBadLength = 5,       // payload size not the command's
  kOutOfRange = 6,      // field `field` outside its range
  kNotFinite = 7,       // field `field` NaN or infinite
  kInconsistent = 8,    // fields in range but not together (C_SA not a rotation)
  kStorageFailed = 9,   // accepted values could not be stored: nothing changed
};
const char* to_string(NakReason r);

struct AckMessage {
  std::uint8_t command_id = 0;
  std::uint16_t command_sequence = 0;
  std::uint32_t settings_crc = 0;  // of the settings now in use
};

struct NakMessage {
  std::uint8_t command_id = 0;
  std::uint16_t command_sequence = 0;
  std::uint8_t reason = 0;   // NakReason
  std::uint8_t field = 0xFF;  // 0-based field index for kOutOfRange/kNotFinite, else 0xFF
};

std::size_t encode_ack(const AckMessage& m, std::uint8_t* out, std::size_t capacity);
bool decode_ack(const std::uint8_t* payload, std::size_t n, AckMessage& out);
std::size_t encode_nak(const NakMessage& m, std::uint8_t* out, std::size_t capacity);
bool decode_nak(const std::uint8_t* payload, std::size_t n, NakMessage& out);

}  // namespace dss::protocol
