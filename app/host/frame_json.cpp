#include "host/frame_json.hpp"

#include "core/dss_assert.hpp"

#include "fix/integrity.hpp"

#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "astro/body.hpp"
#include "firmware/health_names.hpp"
#include "host/fix_record.hpp"
#include "protocol/calibration_cov_link.hpp"
#include "protocol/commands.hpp"

namespace dss::host {

namespace {

// One part of the covariance factor read back (PROTOCOL.md 0x08), as it came: its entries are
// those of the packed factor from `first_entry` on.
std::optional<nlohmann::ordered_json> calibration_cov_to_json(const protocol::Frame& f) {
  using namespace protocol;
  CovReadback check;
  if (!check.add(f.payload, f.payload_size)) return std::nullopt;
  ByteReader r(f.payload, f.payload_size);
  const int part = r.u8();
  nlohmann::ordered_json j{{"type", "calibration_cov"}, {"seq", f.sequence}, {"part", part},
                           {"present", r.u8() != 0}, {"first_entry", kCovPartFirst[part]}};
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (int k = 0; k < kCovPartEntries[part]; ++k) entries.push_back(r.f32());
  j["factor"] = std::move(entries);
  return j;
}

constexpr double kDegPerRad = 57.295779513082320876798;
constexpr double kArcsecPerRad = kDegPerRad * 3600.0;

// Days since 1970-01-01 to the proleptic Gregorian date (H. Hinnant's civil_from_days).
void civil_from_days(std::int64_t z, int& y, unsigned& m, unsigned& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2 ? 1 : 0));
}

std::string fix_error(const protocol::FixMessage& m) {
  if (m.flags & protocol::kFixIntegrityFailed) return "integrity test failed";
  if (m.flags & protocol::kFixIllConditioned) return "ill-conditioned star geometry";
  if (m.n_stars < 3) return "fewer than 3 stars";
  if (m.flags & protocol::kFixStale) return "stale sensor data";
  return "no solution";
}

// Counters by name (the firmware's order, health_names.hpp); any beyond the known names by index.
template <std::size_t N>
nlohmann::ordered_json health_json(const protocol::SensorHealth& h,
                                   const std::array<const char*, N>& names) {
  nlohmann::ordered_json j;
  j["state"] = protocol::to_string(h.state);
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  for (std::uint8_t i = 0; i < h.n_counters; ++i)
    c[i < N ? std::string(names[i]) : "counter_" + std::to_string(i)] = h.counters[i];
  j["counters"] = c;
  return j;
}

}  // namespace

std::string format_utc_us(std::int64_t t_utc_us) {
  std::int64_t days = t_utc_us / 86400000000LL;
  std::int64_t rem = t_utc_us % 86400000000LL;
  if (rem < 0) {
    rem += 86400000000LL;
    --days;
  }
  int y;
  unsigned mo, d;
  civil_from_days(days, y, mo, d);
  const auto us = static_cast<long long>(rem % 1000000);
  const auto s = static_cast<long long>(rem / 1000000);
  char buf[48];
  if (us % 1000 == 0) {
    std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02lld:%02lld:%02lld.%03lldZ", y, mo, d, s / 3600,
                  (s / 60) % 60, s % 60, us / 1000);
  } else {
    std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02lld:%02lld:%02lld.%06lldZ", y, mo, d,
                  s / 3600, (s / 60) % 60, s % 60, us);
  }
  return buf;
}

const char* implausible_fix(const protocol::FixMessage& m) {
  if ((m.flags & protocol::kFixValid) == 0) return nullptr;
  constexpr double kHalfPi = 1.57079632679489661923, kPi = 2.0 * kHalfPi;
  if (!(std::fabs(m.lat_rad) <= kHalfPi)) return "implausible FIX: latitude not finite or beyond 90 deg";
  if (!(std::fabs(m.lon_rad) <= kPi + 1e-9)) return "implausible FIX: longitude not finite or beyond 180 deg";
  if (!(m.sigma_geo_m >= 0.0f) || !std::isfinite(m.sigma_geo_m) || !(m.cov_nn_m2 >= 0.0f) ||
      !(m.cov_ee_m2 >= 0.0f) || !std::isfinite(m.cov_nn_m2) || !std::isfinite(m.cov_ee_m2) ||
      !std::isfinite(m.cov_ne_m2))
    return "implausible FIX: covariance not finite or negative";
  const double nn = m.cov_nn_m2, ne = m.cov_ne_m2, ee = m.cov_ee_m2;
  if (!(ne * ne <= nn * ee * (1.0 + 1e-6)))
    return "implausible FIX: covariance not positive semi-definite";
  if (!(m.rms_residual_arcsec >= 0.0f) || !std::isfinite(m.rms_residual_arcsec))
    return "implausible FIX: RMS residual not finite or negative";
  if (m.n_stars < 3) return "implausible FIX: fewer than 3 stars";
  if (m.n_frames < 1) return "implausible FIX: no frames";
  if (m.t_utc_us < protocol::kMinTimeUtcUs || m.t_utc_us >= protocol::kMaxTimeUtcUs)
    return "implausible FIX: time outside 2000-2100";
  return nullptr;
}

nlohmann::ordered_json fix_to_json(const protocol::FixMessage& m, std::uint16_t sequence) {
  FixRecord r;
  r.t = format_utc_us(m.t_utc_us);  // always stamped: its frame's exposure (pooled: their mean)
  r.valid = (m.flags & protocol::kFixValid) != 0;
  if (!r.valid) r.error = fix_error(m);
  if (const char* why = implausible_fix(m)) {
    r.valid = false;
    r.error = why;
  }
  r.lat_deg = m.lat_rad * kDegPerRad;
  r.lon_deg = m.lon_rad * kDegPerRad;
  r.sigma_geo_m = m.sigma_geo_m;
  r.cov_north_east_m2[0][0] = m.cov_nn_m2;
  r.cov_north_east_m2[0][1] = r.cov_north_east_m2[1][0] = m.cov_ne_m2;
  r.cov_north_east_m2[1][1] = m.cov_ee_m2;
  r.n_stars = m.n_stars;
  r.n_frames = m.n_frames;
  r.rms_residual_arcsec = m.rms_residual_arcsec;
  nlohmann::ordered_json j;
  j["type"] = "fix";
  j.update(to_json(r));
  // The integrity fields come with the INTEGRITY message (merge_integrity).
  j.erase("integrity");
  j.erase("n_excluded");
  j.erase("protection_level_m");
  j["seq"] = sequence;
  j["flags"] = m.flags;
  j["outliers_rejected"] = (m.flags & protocol::kFixOutliersRejected) != 0;
  j["default_calibration"] = (m.flags & protocol::kFixDefaultCalibration) != 0;
  j["ill_conditioned"] = (m.flags & protocol::kFixIllConditioned) != 0;
  j["stale"] = (m.flags & protocol::kFixStale) != 0;
  j["moving"] = (m.flags & protocol::kFixMoving) != 0;
  j["integrity_failed"] = (m.flags & protocol::kFixIntegrityFailed) != 0;
  if (!r.valid) j["n_stars"] = m.n_stars;
  return j;
}

void merge_integrity(nlohmann::ordered_json& j, const protocol::IntegrityMessage& m) {
  const auto state = static_cast<fix::Integrity>(m.state);
  j["integrity"] = m.state < fix::kIntegrityCount ? fix::to_string(state) : "unknown";
  j["n_excluded"] = m.n_excluded;
  j["n_stars"] = m.n_stars;  // the true count (FIX n_stars clamps at 255)
  if (m.flags & protocol::kIntegrityPlAvailable) j["protection_level_m"] = m.protection_level_m;
  else j["protection_level_m"] = nullptr;
}

std::string firmware_source_name(std::uint32_t file_id) {
  static constexpr const char* kNames[] = {
#include "firmware_source_names.inc"
  };
  for (const char* n : kNames)
    if (source_file_id(n) == file_id) return n;
  return "";
}

namespace {

nlohmann::ordered_json assert_json(std::uint32_t count, std::uint32_t file_id, std::uint16_t line, std::int32_t value) {
  char id[12];
  std::snprintf(id, sizeof id, "0x%08x", file_id);
  return {{"count", count}, {"file", firmware_source_name(file_id)}, {"file_id", id}, {"line", line}, {"value", value}};
}

}  // namespace

nlohmann::ordered_json status_to_json(const protocol::StatusMessage& m, std::uint16_t sequence) {
  using namespace protocol;
  nlohmann::ordered_json j;
  j["type"] = "status";
  j["seq"] = sequence;
  if (m.flags & kStatusTimeSet) j["t"] = format_utc_us(m.t_utc_us);
  j["uptime_s"] = static_cast<double>(m.uptime_us) * 1e-6;
  j["time_set"] = (m.flags & kStatusTimeSet) != 0;
  j["default_calibration"] = (m.flags & kStatusDefaultCalibration) != 0;
  j["settings_from_storage"] = (m.flags & kStatusSettingsFromStorage) != 0;
  j["storage_fault"] = (m.flags & kStatusStorageFault) != 0;
  j["moving"] = (m.flags & kStatusMoving) != 0;
  j["settling"] = (m.flags & kStatusSettling) != 0;
  j["settings_sequence"] = m.settings_sequence;
  j["settings_crc"] = m.settings_crc;
  j["last_error"] = {{"source", to_string(static_cast<ErrorSource>(m.last_error_source))},
                     {"code", m.last_error_code},
                     {"uptime_ms", m.last_error_uptime_ms}};
  j["loop_count"] = m.loop_count;
  j["loop_max_us"] = m.loop_max_us;
  j["fixes_sent"] = m.fixes_sent;
  j["fixes_invalid"] = m.fixes_invalid;
  j["fixes_held"] = m.fixes_held;
  j["fixes_stale"] = m.fixes_stale;
  j["outliers_rejected"] = m.outliers_rejected;
  j["commands_ok"] = m.commands_ok;
  j["commands_nak"] = m.commands_nak;
  j["link_bad_frames"] = m.link_bad_frames;
  j["link_tx_dropped"] = m.link_tx_dropped;
  j["stack_free_bytes"] = m.stack_free_bytes;
  j["tracker"] = health_json(m.tracker, firmware::kTrackerCounterNames);
  j["inclinometer"] = health_json(m.inclinometer, firmware::kInclinometerCounterNames);
  j["faulted"] = (m.flags & kStatusFaulted) != 0;
  if (m.assert_count > 0) j["assert"] = assert_json(m.assert_count, m.assert_file_id, m.assert_line, m.assert_value);
  return j;
}

nlohmann::ordered_json settings_to_json(const protocol::Settings& s) {
  const auto& c = s.calibration;
  nlohmann::ordered_json j;
  j["type"] = "settings";
  j["calibration"] = {{"r_x", {c.r_x_rad[0], c.r_x_rad[1], c.r_x_rad[2]}},
                      {"r_y", {c.r_y_rad[0], c.r_y_rad[1], c.r_y_rad[2]}},
                      {"dt_s", c.dt_s},
                      {"dphi_rad", c.dphi_rad},
                      {"S", {c.scale[0], c.scale[1]}},
                      {"K_S", {c.k_scale_per_c[0], c.k_scale_per_c[1]}},
                      {"K_Z", {c.k_zero_rad_per_c[0], c.k_zero_rad_per_c[1]}},
                      {"T_cal_c", c.t_cal_c}};
  j["calibration_set"] = s.calibration_set != 0;
  j["eop"] = {{"dut1_s", s.eop.dut1_s}, {"xp_arcsec", s.eop.xp_arcsec},
              {"yp_arcsec", s.eop.yp_arcsec}, {"dx_mas", s.eop.dx_mas}, {"dy_mas", s.eop.dy_mas}};
  j["atmosphere"] = {{"pressure_hpa", s.atmosphere.pressure_hpa},
                     {"temp_c", s.atmosphere.temp_c},
                     {"rh", s.atmosphere.rh},
                     {"wavelength_um", s.atmosphere.wavelength_um},
                     {"refraction", s.atmosphere.refraction_model ? "bennett" : "refco"}};
  j["noise"] = {{"sigma_star_arcsec", s.noise.sigma_star_arcsec},
                {"sigma_incl_arcsec", s.noise.sigma_incl_arcsec}};
  const double* m = s.mount.c_sa;
  j["c_sa"] = {{m[0], m[1], m[2]}, {m[3], m[4], m[5]}, {m[6], m[7], m[8]}};
  j["deflection"] = {{"xi_arcsec", s.deflection.xi_arcsec}, {"eta_arcsec", s.deflection.eta_arcsec}};
  j["batch"] = {{"frames_per_fix", s.batch.frames_per_fix},
                {"pooling", s.batch.pooling ? "sliding" : "block"},
                {"solver", s.batch.solver ? "unit_norm" : "linear"},
                {"motion_policy", s.batch.motion_policy ? "hold" : "flag"}};
  j["limits"] = {{"max_pair_gap_us", s.limits.max_pair_gap_us},
                 {"outlier_k_sigma", s.limits.retired_outlier_k_sigma},
                 {"motion_incl_sigma_arcsec", s.limits.motion_incl_sigma_arcsec},
                 {"motion_rate_deg_s", s.limits.motion_rate_deg_s},
                 {"settle_ms", s.limits.settle_ms}};
  const auto& in = s.integrity;
  j["noise"]["sigma_floor_arcsec"] = in.sigma_floor_arcsec;
  j["integrity"] = {{"p_false_alarm", in.p_false_alarm},
                    {"integrity_risk", in.integrity_risk},
                    {"p_fault_per_star", in.p_fault_per_star},
                    {"max_excluded", in.max_excluded},
                    {"incl_temp_min_c", in.incl_temp_min_c},
                    {"incl_temp_max_c", in.incl_temp_max_c},
                    {"incl_frozen_frames", in.incl_frozen_frames}};
  j["nmea"] = {{"enabled", s.nmea.enabled != 0},
               {"talker", std::string{static_cast<char>(s.nmea.talker[0]), static_cast<char>(s.nmea.talker[1])}},
               {"sentences", s.nmea.sentences},
               {"every_nth", s.nmea.every_nth}};
  // As the configuration names them (docs/file-formats.md); read_settings checked the code.
  j["body"] = astro::body(static_cast<astro::BodyId>(s.body.body)).name;
  j["height_m"] = s.body.height_m;
  return j;
}

void FrameStreamDecoder::push(const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i, ++offset_) {
    since_delimiter_ = data[i] == 0x00u ? 0 : since_delimiter_ + 1;
    const protocol::RxEvent e = rx_.push(data[i]);
    if (e == protocol::RxEvent::kFrame) {
      handle(rx_.frame());
    } else if (e == protocol::RxEvent::kError && on_error_) {
      on_error_(offset_, std::string("bad frame: ") + protocol::to_string(rx_.error()));
    }
  }
}

void FrameStreamDecoder::flush_fix() {
  if (!pending_fix_) return;
  on_line_(*pending_fix_);
  pending_fix_.reset();
}

void FrameStreamDecoder::finish() {
  flush_fix();
  if (since_delimiter_ == 0) return;
  ++counts_.unterminated;
  if (on_error_)
    on_error_(offset_, "stream ended inside a frame (" + std::to_string(since_delimiter_) +
                           " bytes without the closing 0x00)");
  since_delimiter_ = 0;
}

void FrameStreamDecoder::handle(const protocol::Frame& f) {
  using namespace protocol;
  // A FIX waits for the INTEGRITY message that names it (sent right after it).
  if (f.message_id == kMsgIntegrity) {
    IntegrityMessage m;
    if (!decode_integrity(f.payload, f.payload_size, m)) {
      flush_fix();
      ++counts_.bad_payloads;
      if (on_error_) on_error_(offset_, "bad INTEGRITY payload");
      return;
    }
    ++counts_.integrity;
    if (pending_fix_ && pending_seq_ == m.fix_sequence) {
      merge_integrity(*pending_fix_, m);
      flush_fix();
      return;
    }
    flush_fix();
    nlohmann::ordered_json j{{"type", "integrity"}, {"seq", f.sequence}, {"fix_seq", m.fix_sequence}};
    merge_integrity(j, m);
    on_line_(j);
    return;
  }
  flush_fix();
  auto bad = [&](const char* what) {
    ++counts_.bad_payloads;
    if (on_error_) on_error_(offset_, std::string("bad ") + what + " payload");
  };
  switch (f.message_id) {
    case kMsgFix: {
      FixMessage m;
      if (!decode_fix(f.payload, f.payload_size, m)) return bad("FIX");
      ++counts_.fixes;
      FixMessage shown = m;
      if (const char* why = implausible_fix(m)) {
        ++counts_.implausible_fixes;
        if (on_error_) on_error_(offset_, why);
        shown.flags = static_cast<std::uint16_t>(shown.flags & ~kFixValid);
      }
      if (on_fix) on_fix(shown);
      pending_fix_ = fix_to_json(m, f.sequence);
      pending_seq_ = f.sequence;
      return;
    }
    case kMsgStatus: {
      StatusMessage m;
      if (!decode_status(f.payload, f.payload_size, m)) return bad("STATUS");
      ++counts_.statuses;
      on_line_(status_to_json(m, f.sequence));
      return;
    }
    case kMsgAck: {
      AckMessage m;
      if (!decode_ack(f.payload, f.payload_size, m)) return bad("ACK");
      ++counts_.acks;
      on_line_(nlohmann::ordered_json{{"type", "ack"}, {"seq", f.sequence},
                                      {"command", m.command_id},
                                      {"command_seq", m.command_sequence},
                                      {"settings_crc", m.settings_crc}});
      return;
    }
    case kMsgNak: {
      NakMessage m;
      if (!decode_nak(f.payload, f.payload_size, m)) return bad("NAK");
      ++counts_.naks;
      nlohmann::ordered_json j{{"type", "nak"},
                               {"seq", f.sequence},
                               {"command", m.command_id},
                               {"command_seq", m.command_sequence},
                               {"reason", to_string(static_cast<NakReason>(m.reason))}};
      if (m.field != 0xFF) j["field"] = m.field;
      on_line_(j);
      return;
    }
    case kMsgSettings: {
      Settings s;
      if (!read_settings(f.payload, f.payload_size, s)) return bad("SETTINGS");
      ++counts_.settings;
      nlohmann::ordered_json j = settings_to_json(s);
      j["seq"] = f.sequence;
      on_line_(j);
      return;
    }
    case kMsgCalibrationCov: {
      const std::optional<nlohmann::ordered_json> j = calibration_cov_to_json(f);
      if (!j) return bad("CALIBRATION_COV");
      ++counts_.calibration_cov;
      on_line_(*j);
      return;
    }
    case kMsgFault: {
      FaultMessage m;
      if (!decode_fault(f.payload, f.payload_size, m)) return bad("FAULT");
      ++counts_.faults;
      nlohmann::ordered_json j{{"type", "fault"}, {"seq", f.sequence}, {"uptime_s", m.uptime_ms * 1e-3}};
      j["assert"] = assert_json(m.assert_count, m.file_id, m.line, m.value);
      on_line_(j);
      return;
    }
    default:
      ++counts_.unknown_ids;  // a receiver skips ids it does not know
      return;
  }
}

}  // namespace dss::host
