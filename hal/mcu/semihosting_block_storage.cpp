#include "mcu/semihosting_block_storage.hpp"

#include <cstring>

#include "mcu/semihosting.hpp"

namespace dss::mcu {

namespace {

// Semihosting operation numbers (ARM "Semihosting for AArch32 and AArch64").
constexpr std::int32_t kSysOpen = 0x01, kSysClose = 0x02, kSysWrite = 0x05, kSysRead = 0x06,
                       kSysSeek = 0x0A, kSysFlen = 0x0C;
// SYS_OPEN modes (ISO C fopen): 3 = "r+b", 7 = "w+b".
constexpr std::uint32_t kModeReadWriteBinary = 3, kModeCreateBinary = 7;

std::int32_t sys_open(const char* path, std::uint32_t mode) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(path)),
                                  mode, static_cast<std::uint32_t>(std::strlen(path))};
  return semihosting_call(kSysOpen, block);
}

bool sys_seek(std::int32_t h, std::uint32_t pos) {
  const std::uint32_t block[2] = {static_cast<std::uint32_t>(h), pos};
  return semihosting_call(kSysSeek, block) == 0;
}

// SYS_WRITE / SYS_READ return the number of bytes NOT transferred.
bool sys_write(std::int32_t h, const std::uint8_t* data, std::size_t n) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(h),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data)),
                                  static_cast<std::uint32_t>(n)};
  return semihosting_call(kSysWrite, block) == 0;
}

bool sys_read(std::int32_t h, std::uint8_t* data, std::size_t n) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(h),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data)),
                                  static_cast<std::uint32_t>(n)};
  return semihosting_call(kSysRead, block) == 0;
}

std::int32_t sys_flen(std::int32_t h) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(h)};
  return semihosting_call(kSysFlen, block);
}

}  // namespace

hal::StorageStatus SemihostingBlockStorage::open(const char* path, const Options& options) {
  if (options.raw_block_size <= hal::kBlockOverhead || options.raw_block_size > kMaxRawBlockSize ||
      options.block_count == 0)
    return hal::StorageStatus::kTooLarge;
  close();
  options_ = options;
  block_count_ = options.block_count;
  raw_block_size_ = options.raw_block_size;
  std::int32_t h = sys_open(path, kModeReadWriteBinary);
  if (h < 0) h = sys_open(path, kModeCreateBinary);
  if (h < 0) return hal::StorageStatus::kIoError;
  handle_ = h;
  const std::int32_t len = sys_flen(h);
  const std::size_t want = block_count_ * raw_block_size_;
  if (len < 0 || static_cast<std::size_t>(len) < want) {  // extend erased
    std::memset(raw_, hal::kErasedByte, raw_block_size_);
    for (std::uint32_t b = 0; b < block_count_; ++b) {
      if (len >= 0 && (b + 1) * raw_block_size_ <= static_cast<std::size_t>(len)) continue;
      const hal::StorageStatus st = put_raw(b, raw_);
      if (st != hal::StorageStatus::kOk) return st;
    }
  }
  return hal::StorageStatus::kOk;
}

void SemihostingBlockStorage::close() {
  if (handle_ >= 0) {
    const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle_)};
    semihosting_call(kSysClose, block);
  }
  handle_ = -1;
}

void SemihostingBlockStorage::delay() {
  if (options_.chunk_delay_us == 0 || options_.clock_us == nullptr) return;
  const std::uint64_t until = options_.clock_us() + options_.chunk_delay_us;
  while (options_.clock_us() < until) {
  }
}

hal::StorageStatus SemihostingBlockStorage::put_raw(std::uint32_t block, const std::uint8_t* raw) {
  if (!sys_seek(handle_, static_cast<std::uint32_t>(block * raw_block_size_)))
    return hal::StorageStatus::kIoError;
  for (std::size_t off = 0; off < raw_block_size_; off += kChunkBytes) {
    const std::size_t n = raw_block_size_ - off < kChunkBytes ? raw_block_size_ - off : kChunkBytes;
    if (!sys_write(handle_, raw + off, n)) return hal::StorageStatus::kIoError;
    delay();
  }
  return hal::StorageStatus::kOk;
}

hal::StorageStatus SemihostingBlockStorage::read(std::uint32_t block, std::span<std::uint8_t> out,
                                                 std::size_t& n) {
  if (block >= block_count_) return hal::StorageStatus::kOutOfRange;
  if (handle_ < 0) return hal::StorageStatus::kIoError;
  if (!sys_seek(handle_, static_cast<std::uint32_t>(block * raw_block_size_)) ||
      !sys_read(handle_, raw_, raw_block_size_))
    return hal::StorageStatus::kIoError;
  return hal::decode_block(std::span<const std::uint8_t>(raw_, raw_block_size_), out, n);
}

hal::StorageStatus SemihostingBlockStorage::write(std::uint32_t block,
                                                  std::span<const std::uint8_t> payload) {
  if (block >= block_count_) return hal::StorageStatus::kOutOfRange;
  if (handle_ < 0) return hal::StorageStatus::kIoError;
  const hal::StorageStatus st =
      hal::encode_block(payload, std::span<std::uint8_t>(raw_, raw_block_size_));
  if (st != hal::StorageStatus::kOk) return st;
  return put_raw(block, raw_);
}

hal::StorageStatus SemihostingBlockStorage::erase(std::uint32_t block) {
  if (block >= block_count_) return hal::StorageStatus::kOutOfRange;
  if (handle_ < 0) return hal::StorageStatus::kIoError;
  std::memset(raw_, hal::kErasedByte, raw_block_size_);
  return put_raw(block, raw_);
}

}  // namespace dss::mcu
