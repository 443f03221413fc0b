#include "protocol/calibration_cov_link.hpp"

#include "protocol/byte_io.hpp"
#include "protocol/crc32c.hpp"

namespace dss::protocol {

namespace {

std::size_t part_payload_size(int part) { return 1 + 4 * static_cast<std::size_t>(kCovPartEntries[part]); }

// The first field of `c` outside its range (the group's field list: 0 present, 1 + k entry k),
// -1 when all are in range; `not_finite` tells which kind.
int first_bad_field(const CalibrationCovSettings& c, bool& not_finite) {
  std::uint8_t bytes[encoded_size<CalibrationCovSettings>()];
  const std::size_t n = write_calibration_cov(c, bytes, sizeof bytes);
  CalibrationCovSettings check;
  ByteReader r(bytes, n);
  FieldReader fr(r);
  visit_fields(check, fr);
  not_finite = fr.problem() == FieldReader::kNotFinite;
  return fr.bad_field();
}

// Reads part `part`'s entries into `c` and range-checks the whole; on a bad entry fills `o`.
bool read_part(const Frame& f, int part, CalibrationCovSettings& c, CommandOutcome& o) {
  ByteReader r(f.payload + 1, f.payload_size - 1);
  for (int k = 0; k < kCovPartEntries[part]; ++k) c.factor[kCovPartFirst[part] + k] = r.f32();
  bool not_finite = false;
  const int bad = first_bad_field(c, not_finite);
  if (bad < 0) return true;
  o.reason = not_finite ? NakReason::kNotFinite : NakReason::kOutOfRange;
  o.field = static_cast<std::uint8_t>(1 + (bad - 1) - kCovPartFirst[part]);
  return false;
}

}  // namespace

std::size_t encode_set_calibration_cov(const CalibrationCovSettings& c, int part, std::uint8_t* out,
                                       std::size_t capacity) {
  if (part < 0 || part >= kCovParts) return 0;
  ByteWriter w(out, capacity);
  w.u8(static_cast<std::uint8_t>(part));
  for (int k = 0; k < kCovPartEntries[part]; ++k) w.f32(c.factor[kCovPartFirst[part] + k]);
  return w.ok() ? w.size() : 0;
}

std::size_t encode_clear_calibration_cov(std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.u8(kCovPartClear);
  return w.ok() ? w.size() : 0;
}

CommandOutcome apply_set_calibration_cov(const Frame& f, const Settings& current,
                                         CovUploadStaging& staging, Settings& next) {
  // Whatever this command is, a staged part 0 survives it only as part of an accepted part 1.
  const bool had_first = staging.has_first;
  staging.has_first = false;
  CommandOutcome o;
  if (f.payload_size < 1) {
    o.reason = NakReason::kBadLength;
    return o;
  }
  const std::uint8_t part = f.payload[0];
  if (part > kCovPartClear) {
    o.reason = NakReason::kOutOfRange;
    o.field = 0;
    return o;
  }
  if (f.payload_size != (part == kCovPartClear ? 1 : part_payload_size(part))) {
    o.reason = NakReason::kBadLength;
    return o;
  }
  if (part == kCovPartClear) {
    next = current;
    next.calibration_cov = CalibrationCovSettings{};
    o.settings_changed = true;
    return o;
  }
  const std::uint32_t payload_crc = crc32c(f.payload, f.payload_size);
  if (part == 1 && (!had_first || (staging.completed && payload_crc != staging.completed_part1_crc))) {
    o.reason = NakReason::kInconsistent;
    return o;
  }
  CalibrationCovSettings c;
  c.present = 1;
  if (part == 1)
    for (int k = 0; k < kCovPartEntries[0]; ++k) c.factor[k] = staging.first[k];
  if (!read_part(f, part, c, o)) return o;
  staging.has_first = true;  // part 0 staged, or kept so that a repeated part 1 repeats the upload
  staging.completed = part == 1;
  staging.completed_part1_crc = payload_crc;
  if (part == 0) {
    for (int k = 0; k < kCovPartEntries[0]; ++k) staging.first[k] = c.factor[k];
    return o;  // nothing changes until part 1
  }
  next = current;
  next.calibration_cov = c;
  o.settings_changed = true;
  return o;
}

std::size_t encode_calibration_cov_part(const CalibrationCovSettings& c, int part, std::uint8_t* out,
                                        std::size_t capacity) {
  if (part < 0 || part >= kCovParts) return 0;
  ByteWriter w(out, capacity);
  w.u8(static_cast<std::uint8_t>(part));
  w.u8(c.present);
  for (int k = 0; k < kCovPartEntries[part]; ++k) w.f32(c.factor[kCovPartFirst[part] + k]);
  return w.ok() ? w.size() : 0;
}

bool CovReadback::add(const std::uint8_t* payload, std::size_t n) {
  if (n < 2 || payload[0] >= kCovParts) return false;
  const int part = payload[0];
  if (n != 1 + part_payload_size(part)) return false;
  ByteReader r(payload + 1, n - 1);
  present_[part] = r.u8();
  for (int k = 0; k < kCovPartEntries[part]; ++k) group_.factor[kCovPartFirst[part] + k] = r.f32();
  seen_[part] = true;
  return true;
}

bool CovReadback::result(CalibrationCovSettings& out) const {
  if (!seen_[0] || !seen_[1] || present_[0] != present_[1]) return false;
  CalibrationCovSettings c = group_;
  c.present = present_[0];
  std::uint8_t bytes[encoded_size<CalibrationCovSettings>()];
  const std::size_t n = write_calibration_cov(c, bytes, sizeof bytes);
  return read_calibration_cov(bytes, n, out);
}

}  // namespace dss::protocol
