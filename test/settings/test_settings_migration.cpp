// The settings record across layouts: a record written by layout 1 (the byte fixture beside this
// file, produced by SettingsStore::save of that layout) loads with the groups it lacks at their
// defaults, and the next save stores the current layout.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/fake/fake_block_storage.hpp"
#include "protocol/byte_io.hpp"
#include "settings/settings_store.hpp"

using namespace dss;
using dss::hal::StorageStatus;
using dss::hal::fake::FakeBlockStorage;
using dss::settings::LoadSource;
using dss::settings::SettingsStore;

namespace {

const std::uint8_t kLayout1Record[] = {
#include "settings_record_layout1.inc"
};

// The values the fixture was written with.
void expect_layout1_values(const protocol::Settings& s) {
  EXPECT_EQ(s.calibration.r_x_rad[1], 0.0125);
  EXPECT_EQ(s.calibration.dt_s, -1.5);
  EXPECT_EQ(s.calibration.scale[0], 1.001);
  EXPECT_EQ(s.calibration.t_cal_c, 21.5);
  EXPECT_EQ(s.calibration_set, 1);
  EXPECT_EQ(s.eop.dut1_s, -0.1234);
  EXPECT_EQ(s.atmosphere.pressure_hpa, 1013.25);
  EXPECT_EQ(s.atmosphere.refraction_model, 1);
  EXPECT_EQ(s.noise.sigma_star_arcsec, 5.5);
  EXPECT_EQ(s.deflection.xi_arcsec, 3.25);
  EXPECT_EQ(s.batch.frames_per_fix, 4);
  EXPECT_EQ(s.batch.pooling, 1);
  EXPECT_EQ(s.limits.max_pair_gap_us, 123456u);
  EXPECT_EQ(s.limits.settle_ms, 1500u);
}

}  // namespace

TEST(SettingsMigration, FixtureIsALayout1Record) {
  ASSERT_EQ(sizeof kLayout1Record, 6u + 334u);
  EXPECT_EQ(kLayout1Record[0] | kLayout1Record[1] << 8, 1);  // u16 layout
  EXPECT_EQ(protocol::kLayoutBytes[1], 334);
}

TEST(SettingsMigration, Layout1RecordLoadsWithNmeaAtDefaults) {
  FakeBlockStorage flash(2, 512);
  ASSERT_EQ(flash.write(0, kLayout1Record), StorageStatus::kOk);
  SettingsStore store(flash);
  protocol::Settings s;
  s.nmea.enabled = 1;  // overwritten by the load
  const auto rep = store.load(s);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(rep.corrupt_slots, 0);
  EXPECT_EQ(store.sequence(), 1u);
  expect_layout1_values(s);
  const protocol::NmeaSettings defaults;
  EXPECT_EQ(s.nmea.enabled, defaults.enabled);
  EXPECT_EQ(s.nmea.talker[0], 'G');
  EXPECT_EQ(s.nmea.talker[1], 'P');
  EXPECT_EQ(s.nmea.sentences, defaults.sentences);
  EXPECT_EQ(s.nmea.every_nth, defaults.every_nth);

  // The next save writes the current layout in the other slot; a reboot reads it back.
  s.nmea.enabled = 1;
  s.nmea.every_nth = 3;
  ASSERT_EQ(store.save(s), StorageStatus::kOk);
  std::uint8_t raw[settings::kRecordSize];
  std::size_t n = 0;
  ASSERT_EQ(flash.read(1, raw, n), StorageStatus::kOk);
  EXPECT_EQ(n, settings::kRecordSize);
  EXPECT_EQ(raw[0] | raw[1] << 8, protocol::kSettingsLayout);
  SettingsStore rebooted(flash);
  protocol::Settings back;
  EXPECT_EQ(rebooted.load(back).source, LoadSource::kSlot1);
  expect_layout1_values(back);
  EXPECT_EQ(back.nmea.enabled, 1);
  EXPECT_EQ(back.nmea.every_nth, 3);
}

TEST(SettingsMigration, MislabelledOrUnknownLayoutsAreRefused) {
  // A layout-1 record that claims layout 2 (too short for it), one from a newer firmware, and
  // a layout-2 record cut to layout 1's length but still labelled 2: all corrupt, defaults used.
  std::vector<std::uint8_t> claims2(std::begin(kLayout1Record), std::end(kLayout1Record));
  claims2[0] = 2;
  std::vector<std::uint8_t> newer(std::begin(kLayout1Record), std::end(kLayout1Record));
  newer[0] = static_cast<std::uint8_t>(protocol::kSettingsLayout + 1);
  for (const auto& rec : {claims2, newer}) {
    FakeBlockStorage flash(2, 512);
    ASSERT_EQ(flash.write(0, rec), StorageStatus::kOk);
    SettingsStore store(flash);
    protocol::Settings s;
    const auto rep = store.load(s);
    EXPECT_EQ(rep.source, LoadSource::kDefaults);
    EXPECT_EQ(rep.corrupt_slots, 1);
  }
  // An older layout is read by the same range checks: a value out of range refuses it.
  std::vector<std::uint8_t> bad(std::begin(kLayout1Record), std::end(kLayout1Record));
  protocol::ByteWriter patch(bad.data() + 6 + 6 * 8, 8);  // calibration dt_s
  patch.f64(1000.0);
  protocol::Settings out;
  EXPECT_FALSE(protocol::read_settings_layout(1, bad.data() + 6, bad.size() - 6, out));
  EXPECT_TRUE(protocol::read_settings_layout(1, kLayout1Record + 6, sizeof kLayout1Record - 6, out));
  EXPECT_FALSE(protocol::read_settings_layout(0, kLayout1Record + 6, sizeof kLayout1Record - 6, out));
}

TEST(SettingsMigration, Layout3RecordLoadsOnTheEarthAtHeightZero) {
  // A layout-3 record (calibration ... integrity, 389 bytes) is the current record without the
  // body group: it loads as on the Earth at height 0, and the next save stores layout 4.
  protocol::Settings written;
  written.noise.sigma_star_arcsec = 4.5;
  written.integrity.max_excluded = 3;
  written.body.body = static_cast<std::uint8_t>(protocol::BodyCode::kMars);  // not in layout 3
  written.body.height_m = 1500.0;
  std::uint8_t full[protocol::encoded_size<protocol::Settings>()];
  ASSERT_EQ(protocol::write_settings(written, full, sizeof full), sizeof full);
  std::vector<std::uint8_t> rec(6);
  protocol::ByteWriter header(rec.data(), rec.size());
  header.u16(3);
  header.u32(1);
  rec.insert(rec.end(), full, full + protocol::kLayoutBytes[3]);
  ASSERT_EQ(protocol::kLayoutBytes[3], 389);
  ASSERT_EQ(protocol::kLayoutBytes[4], 398);

  FakeBlockStorage flash(2, 512);
  ASSERT_EQ(flash.write(0, rec), StorageStatus::kOk);
  SettingsStore store(flash);
  protocol::Settings s;
  s.body.body = 2;  // overwritten by the load
  ASSERT_EQ(store.load(s).source, LoadSource::kSlot0);
  EXPECT_EQ(s.noise.sigma_star_arcsec, 4.5);
  EXPECT_EQ(s.integrity.max_excluded, 3);
  EXPECT_EQ(s.body.body, static_cast<std::uint8_t>(protocol::BodyCode::kEarth));
  EXPECT_EQ(s.body.height_m, 0.0);

  s.body = written.body;
  ASSERT_EQ(store.save(s), StorageStatus::kOk);
  SettingsStore rebooted(flash);
  protocol::Settings back;
  ASSERT_EQ(rebooted.load(back).source, LoadSource::kSlot1);
  EXPECT_EQ(back.body.body, static_cast<std::uint8_t>(protocol::BodyCode::kMars));
  EXPECT_EQ(back.body.height_m, 1500.0);
}
