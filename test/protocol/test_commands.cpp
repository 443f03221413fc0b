#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "protocol/commands.hpp"
#include "protocol/crc32c.hpp"
#include "frame_of.hpp"

using namespace dss::protocol;
using dss::protocol::test::Bytes;
using dss::protocol::test::frame_of;

namespace {

template <class Group>
Bytes payload_of(const Group& g) {
  Bytes b(512);
  b.resize(encode_group(g, b.data(), b.size()));
  return b;
}

Bytes bytes_of(const Settings& s) {
  Bytes b(512);
  b.resize(write_settings(s, b.data(), b.size()));
  return b;
}

}  // namespace

TEST(Commands, CalibrationCarriesThe14ParametersAndTcal) {
  EXPECT_EQ(encoded_size<CalibrationSettings>(), 15 * 8);
  CalibrationSettings c;
  c.r_x_rad[1] = 1e-4;
  c.dt_s = 0.3;
  c.dphi_rad = -2e-5;
  c.scale[1] = 1.001;
  c.k_zero_rad_per_c[0] = 1e-6;
  c.t_cal_c = 22.5;
  const Settings current;
  Settings next;
  const Bytes p = payload_of(c);
  const CommandOutcome o = apply_command(frame_of(kCmdSetCalibration, p), current, next);
  ASSERT_EQ(o.reason, NakReason::kNone);
  EXPECT_TRUE(o.settings_changed);
  EXPECT_EQ(next.calibration.r_x_rad[1], 1e-4);
  EXPECT_EQ(next.calibration.dt_s, 0.3);
  EXPECT_EQ(next.calibration.scale[1], 1.001);
  EXPECT_EQ(next.calibration.t_cal_c, 22.5);
  EXPECT_EQ(next.calibration_set, 1);
  EXPECT_EQ(current.calibration_set, 0);
}

TEST(Commands, EveryOutOfRangeOrNonFiniteFieldIsRefusedAndChangesNothing) {
  // Walk every f64 field of the calibration: too big, NaN and Inf each refused with its index.
  const Settings current;
  const Bytes before = bytes_of(current);
  for (int field = 0; field < 15; ++field) {
    for (double bad : {1e9, -1e9, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
      Bytes p = payload_of(CalibrationSettings{});
      std::memcpy(p.data() + 8 * field, &bad, 8);
      Settings next = current;
      next.calibration.t_cal_c = -1.0;  // a sentinel that must survive a refusal
      const CommandOutcome o = apply_command(frame_of(kCmdSetCalibration, p), current, next);
      EXPECT_EQ(o.reason, std::isfinite(bad) ? NakReason::kOutOfRange : NakReason::kNotFinite);
      EXPECT_EQ(o.field, field);
      EXPECT_FALSE(o.settings_changed);
      EXPECT_EQ(next.calibration.t_cal_c, -1.0);
    }
  }
  EXPECT_EQ(bytes_of(current), before);
}

TEST(Commands, RangesOfOtherGroups) {
  const Settings current;
  Settings next;
  EopSettings e;
  e.dut1_s = 0.95;  // |UT1-UTC| stays below 0.9 s
  EXPECT_EQ(apply_command(frame_of(kCmdSetEop, payload_of(e)), current, next).reason,
            NakReason::kOutOfRange);
  e.dut1_s = -0.3;
  EXPECT_EQ(apply_command(frame_of(kCmdSetEop, payload_of(e)), current, next).reason,
            NakReason::kNone);
  EXPECT_EQ(next.eop.dut1_s, -0.3);

  BatchSettings b;
  b.frames_per_fix = 17;
  EXPECT_EQ(apply_command(frame_of(kCmdSetBatch, payload_of(b)), current, next).reason,
            NakReason::kOutOfRange);
  b.frames_per_fix = 0;
  EXPECT_EQ(apply_command(frame_of(kCmdSetBatch, payload_of(b)), current, next).field, 0);
  b = BatchSettings{4, 1, 1, 1};
  ASSERT_EQ(apply_command(frame_of(kCmdSetBatch, payload_of(b)), current, next).reason,
            NakReason::kNone);
  EXPECT_EQ(next.batch.frames_per_fix, 4);

  AtmosphereSettings a;
  a.rh = 1.2;
  const CommandOutcome oa = apply_command(frame_of(kCmdSetAtmosphere, payload_of(a)), current, next);
  EXPECT_EQ(oa.reason, NakReason::kOutOfRange);
  EXPECT_EQ(oa.field, 2);
}

TEST(Commands, MountMustBeARotation) {
  const Settings current;
  Settings next;
  MountSettings m;
  m.c_sa[0] = -1.0;  // a reflection: every entry in range, det = -1
  EXPECT_EQ(apply_command(frame_of(kCmdSetMount, payload_of(m)), current, next).reason,
            NakReason::kInconsistent);
  MountSettings r{{0, -1, 0, 1, 0, 0, 0, 0, 1}};  // 90 deg about z
  EXPECT_EQ(apply_command(frame_of(kCmdSetMount, payload_of(r)), current, next).reason,
            NakReason::kNone);
  EXPECT_EQ(next.mount.c_sa[1], -1.0);
}

TEST(Commands, LengthUnknownIdAndTime) {
  const Settings current;
  Settings next;
  Bytes p = payload_of(EopSettings{});
  p.pop_back();
  EXPECT_EQ(apply_command(frame_of(kCmdSetEop, p), current, next).reason, NakReason::kBadLength);
  EXPECT_EQ(apply_command(frame_of(0x1B, {}), current, next).reason, NakReason::kUnknownCommand);
  EXPECT_EQ(apply_command(frame_of(kCmdGetSettings, {1}), current, next).reason,
            NakReason::kBadLength);
  EXPECT_TRUE(apply_command(frame_of(kCmdGetSettings, {}), current, next).send_settings);

  Bytes t(8);
  encode_set_time(1622520720250000, t.data(), t.size());
  const CommandOutcome ot = apply_command(frame_of(kCmdSetTime, t), current, next);
  EXPECT_EQ(ot.reason, NakReason::kNone);
  EXPECT_TRUE(ot.time_set);
  EXPECT_FALSE(ot.settings_changed);
  EXPECT_EQ(ot.t_utc_us, 1622520720250000);
  encode_set_time(0, t.data(), t.size());  // 1970: a clock that was never set
  EXPECT_EQ(apply_command(frame_of(kCmdSetTime, t), current, next).reason,
            NakReason::kOutOfRange);
}

TEST(Settings, GroupSizesAreThoseOfProtocolMd) {
  EXPECT_EQ(encoded_size<CalibrationSettings>(), 120);
  EXPECT_EQ(encoded_size<EopSettings>(), 40);
  EXPECT_EQ(encoded_size<AtmosphereSettings>(), 33);
  EXPECT_EQ(encoded_size<BatchSettings>(), 4);
  EXPECT_EQ(encoded_size<NoiseSettings>(), 16);
  EXPECT_EQ(encoded_size<MountSettings>(), 72);
  EXPECT_EQ(encoded_size<LimitSettings>(), 32);
  EXPECT_EQ(encoded_size<DeflectionSettings>(), 16);
  EXPECT_EQ(encoded_size<NmeaSettings>(), 5);
  EXPECT_EQ(encoded_size<IntegritySettings>(), 50);
  EXPECT_EQ(encoded_size<BodySettings>(), 9);
  EXPECT_EQ(encoded_size<Settings>(), 398);
}

TEST(Commands, SetNmeaChecksEveryField) {
  const Settings current;
  Settings next;
  NmeaSettings n;
  n.enabled = 1;
  n.talker[1] = 'N';
  n.sentences = 0x03;
  n.every_nth = 5;
  ASSERT_EQ(apply_command(frame_of(kCmdSetNmea, payload_of(n)), current, next).reason, NakReason::kNone);
  EXPECT_EQ(next.nmea.enabled, 1);
  EXPECT_EQ(next.nmea.talker[1], 'N');
  EXPECT_EQ(next.nmea.sentences, 0x03);
  EXPECT_EQ(next.nmea.every_nth, 5);
  EXPECT_EQ(next.noise.sigma_star_arcsec, current.noise.sigma_star_arcsec);  // the rest kept
  // Field index, range: enabled 0..1, talker 'A'..'Z', sentences 0..15, every_nth 1..255.
  const struct {
    int field;
    std::uint8_t value;
  } bad[] = {{0, 2}, {1, 'a'}, {2, '@'}, {3, 0x10}, {4, 0}};
  for (const auto& b : bad) {
    Bytes p = payload_of(n);
    p[static_cast<std::size_t>(b.field)] = b.value;
    Settings untouched;
    const CommandOutcome o = apply_command(frame_of(kCmdSetNmea, p), current, untouched);
    EXPECT_EQ(o.reason, NakReason::kOutOfRange) << b.field;
    EXPECT_EQ(o.field, b.field);
  }
  Bytes p = payload_of(n);
  p.push_back(0);
  EXPECT_EQ(apply_command(frame_of(kCmdSetNmea, p), current, next).reason, NakReason::kBadLength);
}

TEST(Commands, SetBodyChecksItsFieldsAndTheAirOfTheBody) {
  const Settings current;
  Settings next;
  BodySettings b;
  b.body = static_cast<std::uint8_t>(BodyCode::kMars);
  b.height_m = -4500.0;  // Gale crater floor
  const CommandOutcome ok = apply_command(frame_of(kCmdSetBody, payload_of(b)), current, next);
  ASSERT_EQ(ok.reason, NakReason::kNone);
  EXPECT_TRUE(ok.settings_changed);
  EXPECT_EQ(next.body.body, 1);
  EXPECT_EQ(next.body.height_m, -4500.0);
  EXPECT_EQ(next.noise.sigma_star_arcsec, current.noise.sigma_star_arcsec);  // the rest kept
  // Field 0: body 0..2; field 1: height within [-12 km, 30 km], finite.
  struct Bad {
    std::uint8_t body;
    double height_m;
    int field;
    NakReason reason;
  };
  const Bad bad[] = {{3, 0.0, 0, NakReason::kOutOfRange},
                     {255, 0.0, 0, NakReason::kOutOfRange},
                     {1, -12000.5, 1, NakReason::kOutOfRange},
                     {1, 30000.5, 1, NakReason::kOutOfRange},
                     {1, std::numeric_limits<double>::quiet_NaN(), 1, NakReason::kNotFinite},
                     {2, std::numeric_limits<double>::infinity(), 1, NakReason::kNotFinite}};
  for (const Bad& x : bad) {
    Settings untouched;
    const CommandOutcome o = apply_command(frame_of(kCmdSetBody, payload_of(BodySettings{x.body, x.height_m})),
                                           current, untouched);
    EXPECT_EQ(o.reason, x.reason) << int(x.body) << " " << x.height_m;
    EXPECT_EQ(o.field, x.field);
    EXPECT_FALSE(o.settings_changed);
  }
  EXPECT_EQ(apply_command(frame_of(kCmdSetBody, Bytes(8, 0)), current, next).reason, NakReason::kBadLength);
  // The Moon has no air: with a pressure set, moving there is refused (and a pressure there too).
  Settings with_air;
  with_air.atmosphere.pressure_hpa = 1013.25;
  const BodySettings moon{static_cast<std::uint8_t>(BodyCode::kMoon), 0.0};
  EXPECT_EQ(apply_command(frame_of(kCmdSetBody, payload_of(moon)), with_air, next).reason, NakReason::kInconsistent);
  Settings on_moon;
  on_moon.body = moon;
  AtmosphereSettings air;
  air.pressure_hpa = 6.0;
  EXPECT_EQ(apply_command(frame_of(kCmdSetAtmosphere, payload_of(air)), on_moon, next).reason,
            NakReason::kInconsistent);
  // Mars has a CO2 atmosphere of a few hPa.
  Settings on_mars;
  on_mars.body = b;
  air.pressure_hpa = 7.5;
  air.temp_c = -60.0;
  EXPECT_EQ(apply_command(frame_of(kCmdSetAtmosphere, payload_of(air)), on_mars, next).reason, NakReason::kNone);
  // NMEA 0183 is terrestrial (docs/nmea.md): not enabled off the Earth, no body change while on.
  NmeaSettings nmea;
  nmea.enabled = 1;
  EXPECT_EQ(apply_command(frame_of(kCmdSetNmea, payload_of(nmea)), on_mars, next).reason, NakReason::kInconsistent);
  Settings nmea_on;
  nmea_on.nmea.enabled = 1;
  EXPECT_EQ(apply_command(frame_of(kCmdSetBody, payload_of(b)), nmea_on, next).reason, NakReason::kInconsistent);
  EXPECT_EQ(apply_command(frame_of(kCmdSetBody, payload_of(BodySettings{0, 2000.0})), nmea_on, next).reason,
            NakReason::kNone);
}

TEST(Settings, RecordRoundTripsAndIsChecked) {
  Settings s;
  s.noise.sigma_star_arcsec = 5.0;
  s.limits.settle_ms = 500;
  const Bytes b = bytes_of(s);
  EXPECT_EQ(b.size(), static_cast<std::size_t>(encoded_size<Settings>()));
  EXPECT_LE(b.size(), kMaxPayload);
  Settings back;
  ASSERT_TRUE(read_settings(b.data(), b.size(), back));
  EXPECT_EQ(bytes_of(back), b);
  EXPECT_TRUE(settings_valid(back));
  Bytes bad = b;
  bad.pop_back();
  EXPECT_FALSE(read_settings(bad.data(), bad.size(), back));
  back.noise.sigma_star_arcsec = -1.0;
  EXPECT_FALSE(settings_valid(back));
  EXPECT_TRUE(settings_valid(Settings{}));
}
