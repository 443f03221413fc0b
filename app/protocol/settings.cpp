#include "protocol/settings.hpp"

#include "protocol/crc32c.hpp"

namespace dss::protocol {

bool is_rotation(const MountSettings& m) {
  const double* c = m.c_sa;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double d = c[3 * i] * c[3 * j] + c[3 * i + 1] * c[3 * j + 1] + c[3 * i + 2] * c[3 * j + 2];
      if (std::fabs(d - (i == j ? 1.0 : 0.0)) > 1e-6) return false;
    }
  }
  const double det = c[0] * (c[4] * c[8] - c[5] * c[7]) - c[1] * (c[3] * c[8] - c[5] * c[6]) +
                     c[2] * (c[3] * c[7] - c[4] * c[6]);
  return det > 0.0;
}

bool settings_consistent(const Settings& s) {
  const bool airless = s.body.body == static_cast<std::uint8_t>(BodyCode::kMoon);
  const bool on_earth = s.body.body == static_cast<std::uint8_t>(BodyCode::kEarth);
  return is_rotation(s.mount) && s.integrity.incl_temp_min_c < s.integrity.incl_temp_max_c &&
         !(airless && s.atmosphere.pressure_hpa > 0.0) && (on_earth || s.nmea.enabled == 0);
}

namespace {

// A field list's bytes, and their parse with every field in range and nothing left over.
template <class Group>
std::size_t write_fields(const Group& g, std::uint8_t* out, std::size_t capacity) {
  Group copy = g;
  ByteWriter w(out, capacity);
  FieldWriter fw(w);
  visit_fields(copy, fw);
  return w.ok() ? w.size() : 0;
}

template <class Group>
bool read_fields(const std::uint8_t* data, std::size_t n, Group& g) {
  ByteReader r(data, n);
  FieldReader fr(r);
  visit_fields(g, fr);
  return r.done() && fr.problem() == FieldReader::kFine;
}

}  // namespace

std::size_t write_settings(const Settings& s, std::uint8_t* out, std::size_t capacity) {
  return write_fields(s, out, capacity);
}

bool read_settings(const std::uint8_t* data, std::size_t n, Settings& out) {
  Settings s;
  if (!read_fields(data, n, s) || !settings_consistent(s)) return false;
  out = s;
  return true;
}

bool read_settings_layout(std::uint16_t layout, const std::uint8_t* data, std::size_t n,
                          Settings& out) {
  if (layout == 0 || layout > kSettingsLayout) return false;
  if (n != static_cast<std::size_t>(kLayoutBytes[layout])) return false;
  std::uint8_t full[encoded_size<Settings>()];
  if (write_settings(Settings{}, full, sizeof full) != sizeof full) return false;
  for (std::size_t i = 0; i < n; ++i) full[i] = data[i];  // the older layout is a prefix
  return read_settings(full, sizeof full, out);
}

bool settings_valid(const Settings& s) {
  std::uint8_t buf[encoded_size<Settings>()];
  const std::size_t n = write_settings(s, buf, sizeof buf);
  Settings check;
  std::uint8_t cov[encoded_size<CalibrationCovSettings>()];
  const std::size_t n_cov = write_calibration_cov(s.calibration_cov, cov, sizeof cov);
  return n == sizeof buf && read_settings(buf, n, check) && n_cov == sizeof cov &&
         read_calibration_cov(cov, n_cov, check.calibration_cov);
}

bool calibration_cov_consistent(const CalibrationCovSettings& c) {
  if (c.present != 0) return true;
  for (const float x : c.factor)
    if (x != 0.0f) return false;
  return true;
}

std::size_t write_calibration_cov(const CalibrationCovSettings& c, std::uint8_t* out,
                                  std::size_t capacity) {
  return write_fields(c, out, capacity);
}

bool read_calibration_cov(const std::uint8_t* data, std::size_t n, CalibrationCovSettings& out) {
  CalibrationCovSettings c;
  if (!read_fields(data, n, c) || !calibration_cov_consistent(c)) return false;
  out = c;
  return true;
}

std::uint32_t settings_crc(const Settings& s) {
  std::uint8_t buf[encoded_size<Settings>()];
  std::uint8_t cov[encoded_size<CalibrationCovSettings>()];
  const std::size_t n = write_settings(s, buf, sizeof buf);
  const std::size_t n_cov = write_calibration_cov(s.calibration_cov, cov, sizeof cov);
  return crc32c_final(crc32c_update(crc32c_update(kCrc32cInit, buf, n), cov, n_cov));
}

}  // namespace dss::protocol
