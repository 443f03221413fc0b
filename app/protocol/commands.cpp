#include "protocol/commands.hpp"

#include <type_traits>

#include "protocol/calibration_cov_link.hpp"

namespace dss::protocol {

namespace {

template <class Group>
CommandOutcome read_group(const Frame& f, const Settings& current, Group Settings::*member,
                          Settings& next) {
  CommandOutcome o;
  if (f.payload_size != static_cast<std::size_t>(encoded_size<Group>())) {
    o.reason = NakReason::kBadLength;
    return o;
  }
  Settings candidate = current;
  ByteReader r(f.payload, f.payload_size);
  FieldReader fr(r);
  visit_fields(candidate.*member, fr);
  if (fr.problem() != FieldReader::kFine) {
    o.reason = fr.problem() == FieldReader::kNotFinite ? NakReason::kNotFinite
                                                       : NakReason::kOutOfRange;
    o.field = static_cast<std::uint8_t>(fr.bad_field());
    return o;
  }
  if (!settings_consistent(candidate)) {
    o.reason = NakReason::kInconsistent;
    return o;
  }
  if constexpr (std::is_same_v<Group, CalibrationSettings>) {
    candidate.calibration_set = 1;
    candidate.calibration_cov = CalibrationCovSettings{};  // a covariance belongs to its calibration
  }
  o.settings_changed = true;
  next = candidate;
  return o;
}

}  // namespace

CommandOutcome apply_command(const Frame& f, const Settings& current, Settings& next) {
  CovUploadStaging none;
  return apply_command(f, current, none, next);
}

CommandOutcome apply_command(const Frame& f, const Settings& current, CovUploadStaging& staging,
                             Settings& next) {
  if (f.message_id == kCmdSetCalibrationCov) return apply_set_calibration_cov(f, current, staging, next);
  staging.has_first = false;
  CommandOutcome o;
  switch (f.message_id) {
    case kCmdSetTime: {
      ByteReader r(f.payload, f.payload_size);
      const std::int64_t t = r.i64();
      if (!r.done()) {
        o.reason = NakReason::kBadLength;
      } else if (t < kMinTimeUtcUs || t >= kMaxTimeUtcUs) {
        o.reason = NakReason::kOutOfRange;
        o.field = 0;
      } else {
        o.time_set = true;
        o.t_utc_us = t;
      }
      return o;
    }
    case kCmdSetEop: return read_group(f, current, &Settings::eop, next);
    case kCmdSetAtmosphere: return read_group(f, current, &Settings::atmosphere, next);
    case kCmdSetCalibration: return read_group(f, current, &Settings::calibration, next);
    case kCmdSetBatch: return read_group(f, current, &Settings::batch, next);
    case kCmdSetNoise: return read_group(f, current, &Settings::noise, next);
    case kCmdSetMount: return read_group(f, current, &Settings::mount, next);
    case kCmdSetLimits: return read_group(f, current, &Settings::limits, next);
    case kCmdSetDeflection: return read_group(f, current, &Settings::deflection, next);
    case kCmdSetIntegrity: return read_group(f, current, &Settings::integrity, next);
    case kCmdSetNmea: return read_group(f, current, &Settings::nmea, next);
    case kCmdSetBody: return read_group(f, current, &Settings::body, next);
    case kCmdGetSettings:
      if (f.payload_size != 0) o.reason = NakReason::kBadLength;
      else o.send_settings = true;
      return o;
    case kCmdResetSettings:
      if (f.payload_size != 0) {
        o.reason = NakReason::kBadLength;
      } else {
        next = Settings{};
        o.settings_changed = true;
      }
      return o;
    default:
      o.reason = NakReason::kUnknownCommand;
      return o;
  }
}

std::size_t encode_set_time(std::int64_t t_utc_us, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.i64(t_utc_us);
  return w.ok() ? w.size() : 0;
}

}  // namespace dss::protocol
