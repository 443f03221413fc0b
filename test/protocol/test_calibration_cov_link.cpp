// SET_CALIBRATION_COV (0x1D) and the CALIBRATION_COV read-back (0x08), as PROTOCOL.md states
// them: payload sizes, the two-part staging, the ranges with their NAK field indices, the clear
// form, SET_CALIBRATION clearing the covariance, and P = L L^T in the fix configuration.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "protocol/calibration_cov_config.hpp"
#include "protocol/calibration_cov_link.hpp"
#include "protocol/crc32c.hpp"
#include "frame_of.hpp"

using namespace dss::protocol;
using dss::protocol::test::Bytes;
using dss::protocol::test::frame_of;

namespace {

// A factor with every entry nonzero and in range: row i scaled by a tenth of its half-range.
CalibrationCovSettings dense_factor() {
  CalibrationCovSettings c;
  c.present = 1;
  for (int i = 0; i < kCovParams; ++i) {
    const double h = kCalibrationHalfRanges.half[i];
    for (int j = 0; j <= i; ++j)
      c.factor[cov_factor_index(i, j)] =
          static_cast<float>(h * (j == i ? 0.1 : 0.02 * std::sin(1.0 + i + 3.0 * j)));
  }
  return c;
}

Bytes part_payload(const CalibrationCovSettings& c, int part) {
  Bytes b(512);
  b.resize(encode_set_calibration_cov(c, part, b.data(), b.size()));
  return b;
}

// Little-endian f32 into a payload (the command's entry k sits at 1 + 4 k).
void put_f32(Bytes& b, std::size_t at, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(u >> (8 * i));
}

}  // namespace

TEST(CalibrationCovLink, SizesAreThoseOfTheProtocolTable) {
  EXPECT_EQ(kCalibrationHalfRanges.half[0], 0.2);   // r_x1, rad
  EXPECT_EQ(kCalibrationHalfRanges.half[6], 60.0);  // dt, s
  EXPECT_EQ(kCalibrationHalfRanges.half[8], 0.5);   // S_x
  EXPECT_EQ(kCalibrationHalfRanges.half[13], 1e-3);  // K_Z_y, rad per degC
  EXPECT_EQ(encoded_size<CalibrationCovSettings>(), 1 + 105 * 4);
  const CalibrationCovSettings c = dense_factor();
  EXPECT_EQ(part_payload(c, 0).size(), 213u);
  EXPECT_EQ(part_payload(c, 1).size(), 209u);
  std::uint8_t m[kCovPartPayloadMax];
  EXPECT_EQ(encode_calibration_cov_part(c, 0, m, sizeof m), 214u);
  EXPECT_EQ(encode_calibration_cov_part(c, 1, m, sizeof m), 210u);
  EXPECT_EQ(kCmdSetCalibrationCov, 0x1D);
  EXPECT_EQ(kMsgCalibrationCov, 0x08);
}

TEST(CalibrationCovLink, PartZeroStagesAndPartOneCompletes) {
  const CalibrationCovSettings c = dense_factor();
  const Settings current;
  CovUploadStaging staging;
  Settings next;
  next.batch.frames_per_fix = 9;  // a marker: untouched while only staged
  const Bytes p0 = part_payload(c, 0), p1 = part_payload(c, 1);
  CommandOutcome o = apply_command(frame_of(kCmdSetCalibrationCov, p0), current, staging, next);
  EXPECT_EQ(o.reason, NakReason::kNone);
  EXPECT_FALSE(o.settings_changed);
  EXPECT_EQ(next.batch.frames_per_fix, 9);
  o = apply_command(frame_of(kCmdSetCalibrationCov, p1), current, staging, next);
  ASSERT_EQ(o.reason, NakReason::kNone);
  EXPECT_TRUE(o.settings_changed);
  EXPECT_EQ(next.calibration_cov.present, 1);
  EXPECT_EQ(std::memcmp(next.calibration_cov.factor, c.factor, sizeof c.factor), 0);
  EXPECT_EQ(next.batch.frames_per_fix, current.batch.frames_per_fix);  // the rest is current's
  // A repeated part 1 (its ACK lost) completes the same upload again; a different one does not
  // pair itself with the finished upload's part 0.
  Settings again;
  o = apply_command(frame_of(kCmdSetCalibrationCov, p1), current, staging, again);
  EXPECT_EQ(o.reason, NakReason::kNone);
  EXPECT_EQ(std::memcmp(again.calibration_cov.factor, c.factor, sizeof c.factor), 0);
  Bytes other = p1;
  put_f32(other, 1 + 4 * 3, 1e-4f);
  EXPECT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, other), current, staging, again).reason,
            NakReason::kInconsistent);
}

TEST(CalibrationCovLink, PartOneWithoutItsFirstPartIsInconsistent) {
  const CalibrationCovSettings c = dense_factor();
  const Settings current;
  Settings next;
  CovUploadStaging staging;
  EXPECT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, part_payload(c, 1)), current, staging, next).reason,
            NakReason::kInconsistent);
  // Any other command between the parts discards the first.
  ASSERT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, part_payload(c, 0)), current, staging, next).reason,
            NakReason::kNone);
  EXPECT_TRUE(apply_command(frame_of(kCmdGetSettings, {}), current, staging, next).send_settings);
  EXPECT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, part_payload(c, 1)), current, staging, next).reason,
            NakReason::kInconsistent);
  // A refused part (here a part 0 cut short) discards the staged one: no factor of two uploads.
  ASSERT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, part_payload(c, 0)), current, staging, next).reason,
            NakReason::kNone);
  Bytes short0 = part_payload(c, 0);
  short0.pop_back();
  EXPECT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, short0), current, staging, next).reason,
            NakReason::kBadLength);
  EXPECT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, part_payload(c, 1)), current, staging, next).reason,
            NakReason::kInconsistent);
  // The three-argument form has no upload in progress.
  EXPECT_EQ(apply_command(frame_of(kCmdSetCalibrationCov, part_payload(c, 1)), current, next).reason,
            NakReason::kInconsistent);
}

TEST(CalibrationCovLink, RangesAndLengthsAreCheckedWithTheFieldNamed) {
  const CalibrationCovSettings c = dense_factor();
  const Settings current;
  Settings next;
  CovUploadStaging staging;
  auto reason_of = [&](const Bytes& p, std::uint8_t* field = nullptr) {
    const CommandOutcome o = apply_command(frame_of(kCmdSetCalibrationCov, p), current, staging, next);
    if (field) *field = o.field;
    return o.reason;
  };
  std::uint8_t field = 0;
  EXPECT_EQ(reason_of({}), NakReason::kBadLength);
  EXPECT_EQ(reason_of({3}, &field), NakReason::kOutOfRange);
  EXPECT_EQ(field, 0);
  Bytes p0 = part_payload(c, 0);
  p0.pop_back();
  EXPECT_EQ(reason_of(p0), NakReason::kBadLength);
  EXPECT_EQ(reason_of({kCovPartClear, 0}), NakReason::kBadLength);
  // Entry 2 of part 0 is (1, 1), the diagonal of r_x2: negative is out of range.
  p0 = part_payload(c, 0);
  put_f32(p0, 1 + 4 * 2, -1e-3f);
  EXPECT_EQ(reason_of(p0, &field), NakReason::kOutOfRange);
  EXPECT_EQ(field, 3);
  EXPECT_FALSE(staging.has_first);
  // Entry 21 is (6, 0): dt's row may reach +-60 s, no further.
  p0 = part_payload(c, 0);
  put_f32(p0, 1 + 4 * 21, 59.0f);
  EXPECT_EQ(reason_of(p0), NakReason::kNone);
  put_f32(p0, 1 + 4 * 21, 61.0f);
  EXPECT_EQ(reason_of(p0, &field), NakReason::kOutOfRange);
  EXPECT_EQ(field, 22);
  // Part 1's entry k is entry 53 + k; a NaN there is not_finite at field 1 + k.
  ASSERT_EQ(reason_of(part_payload(c, 0)), NakReason::kNone);
  Bytes p1 = part_payload(c, 1);
  put_f32(p1, 1 + 4 * 5, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(reason_of(p1, &field), NakReason::kNotFinite);
  EXPECT_EQ(field, 6);
}

TEST(CalibrationCovLink, ClearAndSetCalibrationRemoveTheCovariance) {
  Settings current;
  current.calibration_cov = dense_factor();
  Settings next;
  CovUploadStaging staging;
  const CommandOutcome o = apply_command(frame_of(kCmdSetCalibrationCov, {kCovPartClear}), current, staging, next);
  ASSERT_EQ(o.reason, NakReason::kNone);
  EXPECT_TRUE(o.settings_changed);
  EXPECT_EQ(next.calibration_cov.present, 0);
  EXPECT_EQ(next.calibration_cov.factor[0], 0.0f);
  // A new calibration comes without the old one's covariance.
  Bytes cal(256);
  cal.resize(encode_group(CalibrationSettings{}, cal.data(), cal.size()));
  ASSERT_EQ(apply_command(frame_of(kCmdSetCalibration, cal), current, staging, next).reason, NakReason::kNone);
  EXPECT_EQ(next.calibration_cov.present, 0);
  EXPECT_EQ(next.calibration_set, 1);
}

TEST(CalibrationCovLink, ReadBackPartsReassembleTheGroupAndTheCrcCoversIt) {
  Settings s;
  s.calibration_cov = dense_factor();
  CovReadback rb;
  std::uint8_t m[kCovPartPayloadMax];
  CalibrationCovSettings got;
  EXPECT_FALSE(rb.result(got));
  ASSERT_TRUE(rb.add(m, encode_calibration_cov_part(s.calibration_cov, 1, m, sizeof m)));
  EXPECT_FALSE(rb.result(got));  // one part is not the group
  ASSERT_TRUE(rb.add(m, encode_calibration_cov_part(s.calibration_cov, 0, m, sizeof m)));
  ASSERT_TRUE(rb.result(got));
  EXPECT_EQ(std::memcmp(got.factor, s.calibration_cov.factor, sizeof got.factor), 0);
  EXPECT_FALSE(rb.add(m, 5));
  // settings_crc: CRC-32C of the SETTINGS payload followed by the group's 421 bytes.
  Bytes all(1024);
  const std::size_t n = write_settings(s, all.data(), all.size());
  const std::size_t n_cov = write_calibration_cov(s.calibration_cov, all.data() + n, all.size() - n);
  ASSERT_EQ(n_cov, 421u);
  EXPECT_EQ(settings_crc(s), crc32c(all.data(), n + n_cov));
  Settings without = s;
  without.calibration_cov = CalibrationCovSettings{};
  EXPECT_NE(settings_crc(without), settings_crc(s));
  // "None" has one encoding: present 0 with a nonzero entry is refused.
  CalibrationCovSettings odd;
  odd.factor[4] = 1e-6f;
  std::uint8_t g[512];
  EXPECT_FALSE(read_calibration_cov(g, write_calibration_cov(odd, g, sizeof g), got));
}

TEST(CalibrationCovLink, PipelineCovarianceIsTheFactorTimesItsTranspose) {
  const CalibrationCovSettings c = dense_factor();
  Eigen::Matrix<double, kCovParams, kCovParams> l = Eigen::Matrix<double, kCovParams, kCovParams>::Zero();
  for (int i = 0; i < kCovParams; ++i)
    for (int j = 0; j <= i; ++j) l(i, j) = static_cast<double>(c.factor[cov_factor_index(i, j)]);
  const Eigen::Matrix<double, kCovParams, kCovParams> want = l * l.transpose();
  const dss::CalibrationCovariance got = calibration_cov_of(c);
  ASSERT_TRUE(got.present);
  for (int i = 0; i < kCovParams; ++i)
    for (int j = 0; j < kCovParams; ++j) {
      EXPECT_NEAR(got.p(i, j), want(i, j), 1e-14 * std::sqrt(want(i, i) * want(j, j))) << i << "," << j;
      EXPECT_EQ(got.p(i, j), got.p(j, i));
    }
  EXPECT_EQ(dss::calibration_cov_valid(got.p), dss::Status::kOk);
  EXPECT_FALSE(calibration_cov_of(CalibrationCovSettings{}).present);
}
