// The calibration covariance's extension blocks (settings_store.hpp): kept across reboots, never
// mixed with another save's record by a power cut, a leftover of an older save read as "none",
// a damaged one making its slot corrupt, and a storage file of two blocks (an older firmware's)
// grown to four with its settings kept.
#include <gtest/gtest.h>

#include <cstdio>
#include <unistd.h>

#include "hal/fake/fake_block_storage.hpp"
#include "hal/posix/file_block_storage.hpp"
#include "settings/settings_store.hpp"

using namespace dss;
using dss::hal::StorageStatus;
using dss::hal::fake::FakeBlockStorage;
using dss::settings::LoadSource;
using dss::settings::SettingsStore;

namespace {

// dt_s marks the save; the covariance's first diagonal entry is tied to it, so that a record
// loaded with another save's covariance shows.
protocol::Settings marked(double dt_s, bool with_cov) {
  protocol::Settings s;
  s.calibration.dt_s = dt_s;
  s.calibration_set = 1;
  if (with_cov) {
    s.calibration_cov.present = 1;
    s.calibration_cov.factor[0] = static_cast<float>(1e-5 * dt_s);
    s.calibration_cov.factor[protocol::cov_factor_index(6, 0)] = 0.01f;
  }
  return s;
}

FakeBlockStorage four_blocks() { return FakeBlockStorage(settings::kStoreBlocks, settings::kStoreRawBlockBytes); }

}  // namespace

TEST(SettingsExtension, CovarianceSurvivesARebootAndAClear) {
  FakeBlockStorage flash = four_blocks();
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  ASSERT_EQ(store.save(marked(1.0, true)), StorageStatus::kOk);
  EXPECT_EQ(flash.writes, 2);  // the extension, then the record
  SettingsStore rebooted(flash);
  rebooted.load(s);
  EXPECT_EQ(s.calibration_cov.present, 1);
  EXPECT_EQ(s.calibration_cov.factor[0], 1e-5f);
  EXPECT_EQ(s.calibration_cov.factor[protocol::cov_factor_index(6, 0)], 0.01f);
  ASSERT_EQ(rebooted.save(marked(2.0, false)), StorageStatus::kOk);
  SettingsStore third(flash);
  third.load(s);
  EXPECT_EQ(s.calibration.dt_s, 2.0);
  EXPECT_EQ(s.calibration_cov.present, 0);
}

TEST(SettingsExtension, PowerCutInEitherWriteNeverMixesTwoSaves) {
  for (int writes_first = 0; writes_first < 2; ++writes_first) {  // the extension's write, the record's
    for (std::size_t cut = 0; cut < settings::kStoreRawBlockBytes; cut += 11) {
      FakeBlockStorage flash = four_blocks();
      {
        SettingsStore store(flash);
        protocol::Settings s;
        store.load(s);
        ASSERT_EQ(store.save(marked(1.0, true)), StorageStatus::kOk);
        ASSERT_EQ(store.save(marked(2.0, true)), StorageStatus::kOk);
        flash.tear_next_write(cut, writes_first);
        store.save(marked(3.0, true));
      }
      SettingsStore rebooted(flash);
      protocol::Settings got;
      const auto rep = rebooted.load(got);
      ASSERT_NE(rep.source, LoadSource::kDefaults) << writes_first << " cut " << cut;
      const double dt = got.calibration.dt_s;
      // Save 3 is whole only when its record's write got through.
      const bool complete = writes_first == 1 && cut >= hal::kBlockOverhead + settings::kRecordSize;
      EXPECT_EQ(dt, complete ? 3.0 : 2.0) << writes_first << " cut " << cut;
      EXPECT_EQ(got.calibration_cov.present, 1);
      EXPECT_EQ(got.calibration_cov.factor[0], static_cast<float>(1e-5 * dt)) << writes_first << " cut " << cut;
    }
  }
}

TEST(SettingsExtension, LeftoverExtensionOfAnotherSaveMeansNoCovariance) {
  FakeBlockStorage flash = four_blocks();
  {
    SettingsStore store(flash);
    protocol::Settings s;
    store.load(s);
    ASSERT_EQ(store.save(marked(1.0, true)), StorageStatus::kOk);  // slot 0, extension sequence 1
  }
  // A firmware without extensions then stores save 2 in slot 0: its record only.
  std::uint8_t rec[settings::kRecordSize];
  protocol::ByteWriter w(rec, sizeof rec);
  w.u16(settings::kRecordFormat);
  w.u32(2);
  ASSERT_EQ(protocol::write_settings(marked(2.0, false), rec + 6, sizeof rec - 6), sizeof rec - 6);
  ASSERT_EQ(flash.write(0, rec), StorageStatus::kOk);
  SettingsStore rebooted(flash);
  protocol::Settings got;
  const auto rep = rebooted.load(got);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(rep.corrupt_slots, 0);
  EXPECT_EQ(got.calibration.dt_s, 2.0);
  EXPECT_EQ(got.calibration_cov.present, 0);  // save 1's covariance is not save 2's
}

// A save whose record lands but reports failure (the data written, the sync failed) is retried
// with the same sequence number; the retry's extension must not pass for the landed record's.
TEST(SettingsExtension, RetriedSaveNeverPairsARecordWithAnotherSavesCovariance) {
  FakeBlockStorage flash = four_blocks();
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  ASSERT_EQ(store.save(marked(1.0, true)), StorageStatus::kOk);  // slot 0
  flash.tear_next_write(settings::kStoreRawBlockBytes, 1);        // save A's record lands, "fails"
  ASSERT_NE(store.save(marked(2.0, false)), StorageStatus::kOk);
  flash.fail_next_write(1);                                       // save B: extension, then a clean failure
  ASSERT_NE(store.save(marked(3.0, true)), StorageStatus::kOk);
  SettingsStore rebooted(flash);
  protocol::Settings got;
  rebooted.load(got);
  ASSERT_EQ(got.calibration.dt_s, 2.0);        // save A's record, which landed
  EXPECT_EQ(got.calibration_cov.present, 0);   // with its own (no) covariance, not save B's
}

TEST(SettingsExtension, DamagedExtensionMakesItsSlotCorrupt) {
  FakeBlockStorage flash = four_blocks();
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  store.save(marked(1.0, true));  // slot 0, extension block 2
  store.save(marked(2.0, true));  // slot 1, extension block 3
  flash.flip_bit(3, 40, 1);
  SettingsStore rebooted(flash);
  const auto rep = rebooted.load(s);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(rep.corrupt_slots, 1);
  EXPECT_EQ(s.calibration.dt_s, 1.0);
  EXPECT_EQ(s.calibration_cov.factor[0], 1e-5f);
}

TEST(SettingsExtension, TwoBlockStorageKeepsSettingsButNoCovariance) {
  FakeBlockStorage flash(2, settings::kStoreRawBlockBytes);
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  EXPECT_EQ(store.save(marked(1.0, true)), StorageStatus::kTooLarge);
  EXPECT_EQ(store.sequence(), 0u);
  EXPECT_EQ(store.save(marked(1.0, false)), StorageStatus::kOk);
}

TEST(SettingsExtension, OlderTwoBlockFileGrowsAndKeepsItsSettings) {
  char path[] = "/tmp/dss_settings_ext_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  std::remove(path);
  {
    hal::posix::FileBlockStorage file;  // as a firmware before the extension opened it
    ASSERT_EQ(file.open(path, 2, settings::kStoreRawBlockBytes), StorageStatus::kOk);
    SettingsStore store(file);
    protocol::Settings s;
    store.load(s);
    ASSERT_EQ(store.save(marked(4.0, false)), StorageStatus::kOk);
  }
  hal::posix::FileBlockStorage file;
  ASSERT_EQ(file.open(path, settings::kStoreBlocks, settings::kStoreRawBlockBytes), StorageStatus::kOk);
  SettingsStore store(file);
  protocol::Settings s;
  const auto rep = store.load(s);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(rep.corrupt_slots, 0);
  EXPECT_EQ(s.calibration.dt_s, 4.0);
  EXPECT_EQ(s.calibration_cov.present, 0);
  ASSERT_EQ(store.save(marked(5.0, true)), StorageStatus::kOk);
  SettingsStore again(file);
  again.load(s);
  EXPECT_EQ(s.calibration_cov.factor[0], 5e-5f);
  std::remove(path);
}
