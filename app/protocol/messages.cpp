#include "protocol/messages.hpp"

#include "protocol/byte_io.hpp"

namespace dss::protocol {

std::size_t encode_fix(const FixMessage& m, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.i64(m.t_utc_us);
  w.f64(m.lat_rad);
  w.f64(m.lon_rad);
  w.f32(m.cov_nn_m2);
  w.f32(m.cov_ne_m2);
  w.f32(m.cov_ee_m2);
  w.f32(m.sigma_geo_m);
  w.f32(m.rms_residual_arcsec);
  w.u8(m.n_stars);
  w.u8(m.n_frames);
  w.u16(m.flags);
  return w.ok() ? w.size() : 0;
}

bool decode_fix(const std::uint8_t* payload, std::size_t n, FixMessage& out) {
  ByteReader r(payload, n);
  FixMessage m;
  m.t_utc_us = r.i64();
  m.lat_rad = r.f64();
  m.lon_rad = r.f64();
  m.cov_nn_m2 = r.f32();
  m.cov_ne_m2 = r.f32();
  m.cov_ee_m2 = r.f32();
  m.sigma_geo_m = r.f32();
  m.rms_residual_arcsec = r.f32();
  m.n_stars = r.u8();
  m.n_frames = r.u8();
  m.flags = r.u16();
  if (!r.done()) return false;
  out = m;
  return true;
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
  w.u64(m.uptime_us);
  w.i64(m.t_utc_us);
  w.u32(m.settings_sequence);
  w.u32(m.settings_crc);
  w.u16(m.flags);
  w.u8(m.last_error_source);
  w.u8(m.last_error_code);
  w.u32(m.last_error_uptime_ms);
  w.u32(m.loop_count);
  w.u32(m.loop_max_us);
  w.u32(m.fixes_sent);
  w.u32(m.fixes_invalid);
  w.u32(m.fixes_held);
  w.u32(m.fixes_stale);
  w.u32(m.outliers_rejected);
  w.u32(m.commands_ok);
  w.u32(m.commands_nak);
  w.u32(m.link_bad_frames);
  w.u32(m.link_tx_dropped);
  w.u32(m.stack_free_bytes);
  write_health(w, m.tracker);
  write_health(w, m.inclinometer);
  return w.ok() ? w.size() : 0;
}

bool decode_status(const std::uint8_t* payload, std::size_t n, StatusMessage& out) {
  ByteReader r(payload, n);
  StatusMessage m;
  m.uptime_us = r.u64();
  m.t_utc_us = r.i64();
  m.settings_sequence = r.u32();
  m.settings_crc = r.u32();
  m.flags = r.u16();
  m.last_error_source = r.u8();
  m.last_error_code = r.u8();
  m.last_error_uptime_ms = r.u32();
  m.loop_count = r.u32();
  m.loop_max_us = r.u32();
  m.fixes_sent = r.u32();
  m.fixes_invalid = r.u32();
  m.fixes_held = r.u32();
  m.fixes_stale = r.u32();
  m.outliers_rejected = r.u32();
  m.commands_ok = r.u32();
  m.commands_nak = r.u32();
  m.link_bad_frames = r.u32();
  m.link_tx_dropped = r.u32();
  m.stack_free_bytes = r.u32();
  if (!read_health(r, m.tracker) || !read_health(r, m.inclinometer) || !r.done()) return false;
  out = m;
  return true;
}

std::size_t encode_ack(const AckMessage& m, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.u8(m.command_id);
  w.u16(m.command_sequence);
  w.u32(m.settings_crc);
  return w.ok() ? w.size() : 0;
}

bool decode_ack(const std::uint8_t* payload, std::size_t n, AckMessage& out) {
  ByteReader r(payload, n);
  AckMessage m;
  m.command_id = r.u8();
  m.command_sequence = r.u16();
  m.settings_crc = r.u32();
  if (!r.done()) return false;
  out = m;
  return true;
}

std::size_t encode_nak(const NakMessage& m, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.u8(m.command_id);
  w.u16(m.command_sequence);
  w.u8(m.reason);
  w.u8(m.field);
  return w.ok() ? w.size() : 0;
}

bool decode_nak(const std::uint8_t* payload, std::size_t n, NakMessage& out) {
  ByteReader r(payload, n);
  NakMessage m;
  m.command_id = r.u8();
  m.command_sequence = r.u16();
  m.reason = r.u8();
  m.field = r.u8();
  if (!r.done()) return false;
  out = m;
  return true;
}

}  // namespace dss::protocol
