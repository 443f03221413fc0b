#pragma once
// Power-fail-safe settings on any hal::BlockStorage: two slots (blocks 0 and 1), each holding
//   u16 layout | u32 sequence | settings record of that layout (protocol/settings.hpp)
// inside the block layer's CRC-32C record, and its extension for the calibration covariance
// (block 2 for slot 0, block 3 for slot 1):
//   u16 kExtensionFormat | u32 CRC-32C of its slot's record (the layout, sequence and settings
//   bytes above) | covariance group (write_calibration_cov).
// save() writes the current layout; load() also reads every older layout, the groups it lacks
// at their defaults (the migration: the next save stores the current layout); a newer layout
// than this firmware knows counts as corrupt. save() always writes the slot NOT in use, with the
// next sequence number (its extension first, its record last), and only then switches to it; so
// a power cut during a write tears at most the slot being written, and load() falls back to the
// other (older, intact) one. An extension that names another record is a leftover of an earlier
// save of that slot (or of a firmware without extensions, or of a retried save): no covariance;
// one that fails its CRC or its checks makes the slot corrupt. The extension is written on every save (present
// or not) when the storage has its blocks. Loaded settings are range-checked like commands:
// a record that passes its CRC but holds a value out of range is refused too. Sequence numbers
// compare with serial-number arithmetic (wrap-safe). A storage of two blocks keeps settings
// without a covariance (saving one is kTooLarge).
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/block_storage.hpp"
#include "protocol/byte_io.hpp"
#include "protocol/crc32c.hpp"
#include "protocol/settings.hpp"

namespace dss::settings {

inline constexpr std::uint16_t kRecordFormat = protocol::kSettingsLayout;
inline constexpr std::size_t kRecordHeader = 2 + 4;
inline constexpr std::size_t kRecordSize = kRecordHeader + protocol::encoded_size<protocol::Settings>();
inline constexpr std::uint16_t kExtensionFormat = 1;
inline constexpr std::size_t kExtensionSize =
    kRecordHeader + protocol::encoded_size<protocol::CalibrationCovSettings>();
// Blocks a storage needs for every setting (two slots and their extensions), and a raw block
// size that holds either record.
inline constexpr std::uint32_t kStoreBlocks = 4;
inline constexpr std::size_t kStoreRawBlockBytes = 512;
static_assert(kRecordSize + hal::kBlockOverhead <= kStoreRawBlockBytes &&
              kExtensionSize + hal::kBlockOverhead <= kStoreRawBlockBytes);

enum class LoadSource : std::uint8_t { kDefaults, kSlot0, kSlot1 };

struct LoadReport {
  LoadSource source = LoadSource::kDefaults;
  std::uint8_t corrupt_slots = 0;  // slots holding something that failed a check (torn, rotten)
  std::uint8_t blank_slots = 0;
  hal::StorageStatus last_error = hal::StorageStatus::kOk;  // of a failing slot, kOk if none
};

template <hal::BlockStorage Storage>
class SettingsStore {
 public:
  explicit SettingsStore(Storage& storage) : storage_(storage) {}

  // Reads both slots and keeps the newer valid one (defaults when neither is). Never fails:
  // what went wrong is in the report.
  LoadReport load(protocol::Settings& out) {
    LoadReport rep;
    Slot s[2];
    for (std::uint32_t b = 0; b < 2; ++b) {
      s[b] = read_slot(b);
      if (s[b].status == hal::StorageStatus::kBlank) {
        ++rep.blank_slots;
      } else if (!s[b].valid) {
        ++rep.corrupt_slots;
        rep.last_error = s[b].status == hal::StorageStatus::kOk ? hal::StorageStatus::kCorrupt
                                                                 : s[b].status;
      }
    }
    int pick = -1;
    if (s[0].valid && s[1].valid) pick = newer(s[1].sequence, s[0].sequence) ? 1 : 0;
    else if (s[0].valid) pick = 0;
    else if (s[1].valid) pick = 1;
    if (pick < 0) {
      out = protocol::Settings{};
      active_ = -1;
      sequence_ = 0;
      rep.source = LoadSource::kDefaults;
      return rep;
    }
    out = s[pick].settings;
    active_ = pick;
    sequence_ = s[pick].sequence;
    rep.source = pick == 0 ? LoadSource::kSlot0 : LoadSource::kSlot1;
    return rep;
  }

  // Stores `s` in the other slot with the next sequence number. On any failure the slot in use
  // and the sequence stay as they were.
  hal::StorageStatus save(const protocol::Settings& s) {
    const std::uint32_t seq = sequence_ + 1u == 0u ? 1u : sequence_ + 1u;  // 0 means "never saved"
    const std::uint32_t target = active_ == 0 ? 1u : 0u;
    std::uint8_t rec[kRecordSize];
    protocol::ByteWriter w(rec, sizeof rec);
    w.u16(kRecordFormat);
    w.u32(seq);
    const std::size_t n = protocol::write_settings(s, rec + w.size(), sizeof rec - w.size());
    if (!w.ok() || n + 6 != kRecordSize) return hal::StorageStatus::kTooLarge;
    if (storage_.block_count() >= kStoreBlocks) {
      // Written even without a covariance, and bound to this record's bytes, so that a slot's
      // extension is always its own record's (a retried save reuses the sequence number).
      const hal::StorageStatus st = save_extension(target, protocol::crc32c(rec, kRecordSize), s.calibration_cov);
      if (st != hal::StorageStatus::kOk) return st;
    } else if (s.calibration_cov.present != 0) {
      return hal::StorageStatus::kTooLarge;
    }
    const hal::StorageStatus st = storage_.write(target, std::span<const std::uint8_t>(rec, kRecordSize));
    if (st != hal::StorageStatus::kOk) return st;
    active_ = static_cast<int>(target);
    sequence_ = seq;
    return hal::StorageStatus::kOk;
  }

  std::uint32_t sequence() const { return sequence_; }  // 0: nothing stored yet
  int active_slot() const { return active_; }           // -1: none

 private:
  struct Slot {
    hal::StorageStatus status = hal::StorageStatus::kBlank;
    bool valid = false;
    std::uint32_t sequence = 0;
    protocol::Settings settings;
  };

  static bool newer(std::uint32_t a, std::uint32_t b) {
    return static_cast<std::int32_t>(a - b) > 0;
  }

  hal::StorageStatus save_extension(std::uint32_t slot, std::uint32_t record_crc,
                                    const protocol::CalibrationCovSettings& cov) {
    std::uint8_t ext[kExtensionSize];
    protocol::ByteWriter w(ext, sizeof ext);
    w.u16(kExtensionFormat);
    w.u32(record_crc);
    const std::size_t n = protocol::write_calibration_cov(cov, ext + w.size(), sizeof ext - w.size());
    if (!w.ok() || n + kRecordHeader != kExtensionSize) return hal::StorageStatus::kTooLarge;
    return storage_.write(slot + 2u, std::span<const std::uint8_t>(ext, kExtensionSize));
  }

  // The slot's covariance: false when its extension is there but damaged (the slot is then
  // corrupt); absent when blank, missing or left from another save.
  bool read_extension(std::uint32_t slot, std::uint32_t record_crc, protocol::CalibrationCovSettings& out,
                      hal::StorageStatus& status) {
    out = protocol::CalibrationCovSettings{};
    if (storage_.block_count() < kStoreBlocks) return true;
    std::uint8_t ext[kExtensionSize];
    std::size_t n = 0;
    const hal::StorageStatus st = storage_.read(slot + 2u, std::span<std::uint8_t>(ext, sizeof ext), n);
    if (st == hal::StorageStatus::kBlank) return true;
    status = st;
    if (st != hal::StorageStatus::kOk || n != kExtensionSize) return false;
    protocol::ByteReader r(ext, kRecordHeader);
    const std::uint16_t format = r.u16();
    if (r.u32() != record_crc) return true;  // another record's
    return format == kExtensionFormat &&
           protocol::read_calibration_cov(ext + kRecordHeader, n - kRecordHeader, out);
  }

  Slot read_slot(std::uint32_t block) {
    Slot s;
    std::uint8_t rec[kRecordSize];
    std::size_t n = 0;
    s.status = storage_.read(block, std::span<std::uint8_t>(rec, sizeof rec), n);
    if (s.status != hal::StorageStatus::kOk || n < kRecordHeader) return s;
    protocol::ByteReader r(rec, kRecordHeader);
    const std::uint16_t layout = r.u16();
    s.sequence = r.u32();
    if (s.sequence == 0) return s;
    s.valid = protocol::read_settings_layout(layout, rec + kRecordHeader, n - kRecordHeader, s.settings);
    if (s.valid && !read_extension(block, protocol::crc32c(rec, n), s.settings.calibration_cov, s.status)) {
      s.valid = false;
      if (s.status == hal::StorageStatus::kOk) s.status = hal::StorageStatus::kCorrupt;
    }
    return s;
  }

  Storage& storage_;
  int active_ = -1;
  std::uint32_t sequence_ = 0;
};

}  // namespace dss::settings
