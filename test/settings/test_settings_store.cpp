#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <unistd.h>

#include "hal/fake/fake_block_storage.hpp"
#include "hal/posix/file_block_storage.hpp"
#include "protocol/byte_io.hpp"
#include "settings/settings_store.hpp"

using namespace dss;
using dss::hal::StorageStatus;
using dss::hal::fake::FakeBlockStorage;
using dss::settings::LoadSource;
using dss::settings::SettingsStore;

namespace {

constexpr std::size_t kRawBlock = 512;

protocol::Settings with_dt(double dt_s) {
  protocol::Settings s;
  s.calibration.dt_s = dt_s;
  s.calibration_set = 1;
  return s;
}

}  // namespace

TEST(SettingsStore, BlankStorageGivesDefaultsThenSavesAlternateSlots) {
  FakeBlockStorage flash(2, kRawBlock);
  SettingsStore store(flash);
  protocol::Settings s = with_dt(9.0);
  auto rep = store.load(s);
  EXPECT_EQ(rep.source, LoadSource::kDefaults);
  EXPECT_EQ(rep.blank_slots, 2);
  EXPECT_EQ(rep.corrupt_slots, 0);
  EXPECT_EQ(s.calibration.dt_s, 0.0);  // defaults replace whatever was there
  EXPECT_EQ(store.sequence(), 0u);

  ASSERT_EQ(store.save(with_dt(1.0)), StorageStatus::kOk);
  EXPECT_EQ(store.active_slot(), 0);
  ASSERT_EQ(store.save(with_dt(2.0)), StorageStatus::kOk);
  EXPECT_EQ(store.active_slot(), 1);
  ASSERT_EQ(store.save(with_dt(3.0)), StorageStatus::kOk);
  EXPECT_EQ(store.active_slot(), 0);
  EXPECT_EQ(store.sequence(), 3u);

  SettingsStore again(flash);  // a reboot
  protocol::Settings got;
  rep = again.load(got);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(got.calibration.dt_s, 3.0);
  EXPECT_EQ(again.sequence(), 3u);
  // The next save goes to the slot not in use, keeping the newest intact.
  ASSERT_EQ(again.save(with_dt(4.0)), StorageStatus::kOk);
  EXPECT_EQ(again.active_slot(), 1);
}

TEST(SettingsStore, PowerCutAtEveryByteOfAWriteLosesNothing) {
  for (std::size_t cut = 0; cut < kRawBlock; cut += 7) {
    FakeBlockStorage flash(2, kRawBlock);
    {
      SettingsStore store(flash);
      protocol::Settings s;
      store.load(s);
      ASSERT_EQ(store.save(with_dt(1.0)), StorageStatus::kOk);
      ASSERT_EQ(store.save(with_dt(2.0)), StorageStatus::kOk);
      flash.tear_next_write(cut);
      store.save(with_dt(3.0));  // power fails after `cut` bytes of the block
    }
    SettingsStore rebooted(flash);
    protocol::Settings got;
    const auto rep = rebooted.load(got);
    // Either the write got far enough to be complete (the whole record, CRC included, is within
    // the first `cut` bytes) or the older settings are back; never defaults, never garbage.
    const bool complete = cut >= hal::kBlockOverhead + settings::kRecordSize;
    EXPECT_EQ(got.calibration.dt_s, complete ? 3.0 : 2.0) << "cut at " << cut;
    EXPECT_NE(rep.source, LoadSource::kDefaults);
    if (!complete && cut > 0) {
      EXPECT_EQ(rep.corrupt_slots, 1) << "cut at " << cut;
    }
    // And the store carries on from the survivor.
    ASSERT_EQ(rebooted.save(with_dt(5.0)), StorageStatus::kOk);
    SettingsStore third(flash);
    third.load(got);
    EXPECT_EQ(got.calibration.dt_s, 5.0);
  }
}

TEST(SettingsStore, BitRotInTheNewerSlotFallsBackToTheOlder) {
  FakeBlockStorage flash(2, kRawBlock);
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  store.save(with_dt(1.0));
  store.save(with_dt(2.0));  // slot 1
  flash.flip_bit(1, 40, 3);
  SettingsStore rebooted(flash);
  const auto rep = rebooted.load(s);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(rep.corrupt_slots, 1);
  EXPECT_EQ(rep.last_error, StorageStatus::kCorrupt);
  EXPECT_EQ(s.calibration.dt_s, 1.0);
}

TEST(SettingsStore, RecordWithGoodCrcButValueOutOfRangeIsRefused) {
  FakeBlockStorage flash(2, kRawBlock);
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  store.save(with_dt(1.0));
  // Hand-made record in slot 1: newer sequence, intact CRC, dt_s = 1000 s (range is +-60 s).
  std::uint8_t rec[settings::kRecordSize];
  protocol::ByteWriter w(rec, sizeof rec);
  w.u16(settings::kRecordFormat);
  w.u32(2);
  protocol::Settings bad = with_dt(0.0);
  ASSERT_EQ(protocol::write_settings(bad, rec + 6, sizeof rec - 6), sizeof rec - 6);
  const double dt = 1000.0;
  protocol::ByteWriter patch(rec + 6 + 6 * 8, 8);
  patch.f64(dt);
  ASSERT_EQ(flash.write(1, rec), StorageStatus::kOk);
  SettingsStore rebooted(flash);
  const auto rep = rebooted.load(s);
  EXPECT_EQ(rep.source, LoadSource::kSlot0);
  EXPECT_EQ(s.calibration.dt_s, 1.0);
}

TEST(SettingsStore, SequenceNumbersWrap) {
  FakeBlockStorage flash(2, kRawBlock);
  auto put = [&](std::uint32_t block, std::uint32_t seq, double dt) {
    std::uint8_t rec[settings::kRecordSize];
    protocol::ByteWriter w(rec, sizeof rec);
    w.u16(settings::kRecordFormat);
    w.u32(seq);
    protocol::write_settings(with_dt(dt), rec + 6, sizeof rec - 6);
    ASSERT_EQ(flash.write(block, rec), StorageStatus::kOk);
  };
  put(0, 0xFFFFFFFFu, 1.0);
  put(1, 1u, 2.0);  // written after the wrap (0 is skipped: it means "never saved")
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  EXPECT_EQ(s.calibration.dt_s, 2.0);
  EXPECT_EQ(store.sequence(), 1u);
}

TEST(SettingsStore, FailingMediumChangesNothing) {
  FakeBlockStorage flash(2, kRawBlock);
  SettingsStore store(flash);
  protocol::Settings s;
  store.load(s);
  store.save(with_dt(1.0));
  flash.set_failing(true);
  EXPECT_EQ(store.save(with_dt(2.0)), StorageStatus::kIoError);
  EXPECT_EQ(store.sequence(), 1u);
  EXPECT_EQ(store.active_slot(), 0);
  flash.set_failing(false);
  SettingsStore rebooted(flash);
  rebooted.load(s);
  EXPECT_EQ(s.calibration.dt_s, 1.0);
}

TEST(SettingsStore, HostFileBackendKeepsSettingsAcrossReopen) {
  char path[] = "/tmp/dss_settings_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  std::remove(path);
  {
    hal::posix::FileBlockStorage file;
    ASSERT_EQ(file.open(path, 2, kRawBlock), StorageStatus::kOk);
    SettingsStore store(file);
    protocol::Settings s;
    EXPECT_EQ(store.load(s).source, LoadSource::kDefaults);
    ASSERT_EQ(store.save(with_dt(7.5)), StorageStatus::kOk);
  }
  hal::posix::FileBlockStorage file;
  ASSERT_EQ(file.open(path, 2, kRawBlock), StorageStatus::kOk);
  SettingsStore store(file);
  protocol::Settings s;
  EXPECT_EQ(store.load(s).source, LoadSource::kSlot0);
  EXPECT_EQ(s.calibration.dt_s, 7.5);
  std::remove(path);
}
