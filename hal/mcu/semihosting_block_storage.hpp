#pragma once
// Block storage for the emulated board, which has no flash: a file on the host opened through
// semihosting (SYS_OPEN / SYS_SEEK / SYS_READ / SYS_WRITE / SYS_CLOSE), raw blocks in the layout
// of hal/block_storage.hpp. A write is programmed in chunks (one semihosting call each, like
// flash pages) with an optional delay per chunk standing in for the programming time, so a power
// cut (QEMU killed) can land inside a write and leave a torn block, as on real flash.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/block_storage.hpp"

namespace dss::mcu {

class SemihostingBlockStorage {
 public:
  static constexpr std::size_t kMaxRawBlockSize = 512;
  static constexpr std::size_t kChunkBytes = 32;

  struct Options {
    std::uint32_t block_count = 2;
    std::size_t raw_block_size = 512;
    // Busy-wait after each chunk (flash programming time; 0: none), timed by `clock_us`.
    std::uint32_t chunk_delay_us = 0;
    // Returns a monotonic µs clock for the delay (nullptr: no delay).
    std::uint64_t (*clock_us)() = nullptr;
  };

  // Opens (creating erased when missing) the host file `path` (NUL-terminated).
  hal::StorageStatus open(const char* path, const Options& options);
  void close();

  std::uint32_t block_count() const { return block_count_; }
  std::size_t payload_capacity() const { return raw_block_size_ - hal::kBlockOverhead; }
  hal::StorageStatus read(std::uint32_t block, std::span<std::uint8_t> out, std::size_t& n);
  hal::StorageStatus write(std::uint32_t block, std::span<const std::uint8_t> payload);
  hal::StorageStatus erase(std::uint32_t block);

 private:
  hal::StorageStatus put_raw(std::uint32_t block, const std::uint8_t* raw);
  void delay();
  std::int32_t handle_ = -1;
  std::uint32_t block_count_ = 0;
  std::size_t raw_block_size_ = hal::kBlockOverhead + 1;
  Options options_{};
  std::uint8_t raw_[kMaxRawBlockSize] = {};
};
static_assert(hal::BlockStorage<SemihostingBlockStorage>);

}  // namespace dss::mcu
