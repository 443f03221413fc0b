#include "protocol/messages.hpp"

#include "protocol/byte_io.hpp"

namespace dss::protocol {

namespace {

// Each message's fields in wire order, once: the encoder walks them with a ByteWriter (Msg is
// const) and the decoder with a ByteReader, so the two cannot drift apart.
template <class Msg, class Io>
void fix_fields(Msg& m, Io& io) {
  io.field(m.t_utc_us);
  io.field(m.lat_rad);
  io.field(m.lon_rad);
  io.field(m.cov_nn_m2);
  io.field(m.cov_ne_m2);
  io.field(m.cov_ee_m2);
  io.field(m.sigma_geo_m);
  io.field(m.rms_residual_arcsec);
  io.field(m.n_stars);
  io.field(m.n_frames);
  io.field(m.flags);
}

template <class Msg, class Io>
void integrity_fields(Msg& m, Io& io) {
  io.field(m.fix_sequence);
  io.field(m.state);
  io.field(m.flags);
  io.field(m.n_stars);
  io.field(m.n_excluded);
  io.field(m.n_frames);
  io.field(m.reserved);
  io.field(m.protection_level_m);
}

template <class Msg, class Io>
void status_fields(Msg& m, Io& io) {  // the two health blocks follow (write_health / read_health)
  io.field(m.uptime_us);
  io.field(m.t_utc_us);
  io.field(m.settings_sequence);
  io.field(m.settings_crc);
  io.field(m.flags);
  io.field(m.last_error_source);
  io.field(m.last_error_code);
  io.field(m.last_error_uptime_ms);
  io.field(m.loop_count);
  io.field(m.loop_max_us);
  io.field(m.fixes_sent);
  io.field(m.fixes_invalid);
  io.field(m.fixes_held);
  io.field(m.fixes_stale);
  io.field(m.outliers_rejected);
  io.field(m.commands_ok);
  io.field(m.commands_nak);
  io.field(m.link_bad_frames);
  io.field(m.link_tx_dropped);
  io.field(m.stack_free_bytes);
}

template <class Msg, class Io>
void status_assert_fields(Msg& m, Io& io) {  // after the two health blocks
  io.field(m.assert_count);
  io.field(m.assert_file_id);
  io.field(m.assert_line);
  io.field(m.assert_value);
}

template <class Msg, class Io>
void fault_fields(Msg& m, Io& io) {
  io.field(m.assert_count);
  io.field(m.file_id);
  io.field(m.line);
  io.field(m.value);
  io.field(m.uptime_ms);
}

template <class Msg, class Io>
void ack_fields(Msg& m, Io& io) {
  io.field(m.command_id);
  io.field(m.command_sequence);
  io.field(m.settings_crc);
}

template <class Msg, class Io>
void nak_fields(Msg& m, Io& io) {
  io.field(m.command_id);
  io.field(m.command_sequence);
  io.field(m.reason);
  io.field(m.field);
}

// A message without trailing blocks: every field, then the exact-length check.
template <class Msg, void (*Fields)(const Msg&, ByteWriter&)>
std::size_t encode_plain(const Msg& m, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  Fields(m, w);
  return w.ok() ? w.size() : 0;
}

template <class Msg, void (*Fields)(Msg&, ByteReader&)>
bool decode_plain(const std::uint8_t* payload, std::size_t n, Msg& out) {
  ByteReader r(payload, n);
  Msg m;
  Fields(m, r);
  if (!r.done()) return false;
  out = m;
  return true;
}

}  // namespace

std::size_t encode_fix(const FixMessage& m, std::uint8_t* out, std::size_t capacity) {
  return encode_plain<FixMessage, fix_fields<const FixMessage, ByteWriter>>(m, out, capacity);
}

bool decode_fix(const std::uint8_t* payload, std::size_t n, FixMessage& out) {
  return decode_plain<FixMessage, fix_fields<FixMessage, ByteReader>>(payload, n, out);
}

std::size_t encode_integrity(const IntegrityMessage& m, std::uint8_t* out, std::size_t capacity) {
  return encode_plain<IntegrityMessage, integrity_fields<const IntegrityMessage, ByteWriter>>(m, out, capacity);
}

bool decode_integrity(const std::uint8_t* payload, std::size_t n, IntegrityMessage& out) {
  return decode_plain<IntegrityMessage, integrity_fields<IntegrityMessage, ByteReader>>(payload, n, out);
}

std::size_t encode_fault(const FaultMessage& m, std::uint8_t* out, std::size_t capacity) {
  return encode_plain<FaultMessage, fault_fields<const FaultMessage, ByteWriter>>(m, out, capacity);
}

bool decode_fault(const std::uint8_t* payload, std::size_t n, FaultMessage& out) {
  return decode_plain<FaultMessage, fault_fields<FaultMessage, ByteReader>>(payload, n, out);
}

const char* to_string(SensorState s) {
  switch (s) {
    case SensorState::kNoData: return "no_data";
    case SensorState::kOk: return "ok";
    case SensorState::kStale: return "stale";
    case SensorState::kError: return "error";
  }
  return "unknown";
}

const char* to_string(ErrorSource s) {
  switch (s) {
    case ErrorSource::kNone: return "none";
    case ErrorSource::kTracker: return "tracker";
    case ErrorSource::kInclinometer: return "inclinometer";
    case ErrorSource::kCommandLink: return "command_link";
    case ErrorSource::kSolver: return "solver";
    case ErrorSource::kStorage: return "storage";
    case ErrorSource::kAssert: return "assert";
  }
  return "unknown";
}

const char* to_string(NakReason r) {
  switch (r) {
    case NakReason::kNone: return "none";
    case NakReason::kBadCrc: return "bad_crc";
    case NakReason::kBadFraming: return "bad_framing";
    case NakReason::kBadVersion: return "bad_version";
    case NakReason::kUnknownCommand: return "unknown_command";
    case NakReason::kBadLength: return "bad_length";
    case NakReason::kOutOfRange: return "out_of_range";
    case NakReason::kNotFinite: return "not_finite";
    case NakReason::kInconsistent: return "inconsistent";
    case NakReason::kStorageFailed: return "storage_failed";
  }
  return "unknown";
}

namespace {

void write_health(ByteWriter& w, const SensorHealth& h) {
  const std::uint8_t n = h.n_counters <= kMaxSensorCounters
                             ? h.n_counters
                             : static_cast<std::uint8_t>(kMaxSensorCounters);
  w.u8(static_cast<std::uint8_t>(h.state));
  w.u8(n);
  for (std::uint8_t i = 0; i < n; ++i) w.u32(h.counters[i]);
}

bool read_health(ByteReader& r, SensorHealth& h) {
  const std::uint8_t state = r.u8();
  const std::uint8_t n = r.u8();
  if (!r.ok() || state > static_cast<std::uint8_t>(SensorState::kError) || n > kMaxSensorCounters)
    return false;
  h.state = static_cast<SensorState>(state);
  h.n_counters = n;
  for (std::uint8_t i = 0; i < n; ++i) h.counters[i] = r.u32();
  return r.ok();
}

}  // namespace

std::size_t encode_status(const StatusMessage& m, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  status_fields(m, w);
  write_health(w, m.tracker);
  write_health(w, m.inclinometer);
  status_assert_fields(m, w);
  return w.ok() ? w.size() : 0;
}

bool decode_status(const std::uint8_t* payload, std::size_t n, StatusMessage& out) {
  ByteReader r(payload, n);
  StatusMessage m;
  status_fields(m, r);
  if (!read_health(r, m.tracker) || !read_health(r, m.inclinometer)) return false;
  if (r.remaining() > 0) status_assert_fields(m, r);  // absent in a STATUS of an older firmware
  if (!r.done()) return false;
  out = m;
  return true;
}

std::size_t encode_ack(const AckMessage& m, std::uint8_t* out, std::size_t capacity) {
  return encode_plain<AckMessage, ack_fields<const AckMessage, ByteWriter>>(m, out, capacity);
}

bool decode_ack(const std::uint8_t* payload, std::size_t n, AckMessage& out) {
  return decode_plain<AckMessage, ack_fields<AckMessage, ByteReader>>(payload, n, out);
}

std::size_t encode_nak(const NakMessage& m, std::uint8_t* out, std::size_t capacity) {
  return encode_plain<NakMessage, nak_fields<const NakMessage, ByteWriter>>(m, out, capacity);
}

bool decode_nak(const std::uint8_t* payload, std::size_t n, NakMessage& out) {
  return decode_plain<NakMessage, nak_fields<NakMessage, ByteReader>>(payload, n, out);
}

}  // namespace dss::protocol
