#include "hal/fake/fake_block_storage.hpp"

#include <algorithm>

namespace dss::hal::fake {

FakeBlockStorage::FakeBlockStorage(std::uint32_t block_count, std::size_t raw_block_size)
    : block_count_(block_count),
      raw_block_size_(std::max(raw_block_size, kBlockOverhead)),
      mem_(static_cast<std::size_t>(block_count) * raw_block_size_, kErasedByte) {}

std::span<std::uint8_t> FakeBlockStorage::raw(std::uint32_t block) {
  return std::span<std::uint8_t>(mem_).subspan(block * raw_block_size_, raw_block_size_);
}

StorageStatus FakeBlockStorage::read(std::uint32_t block, std::span<std::uint8_t> out,
                                     std::size_t& n) {
  ++reads;
  if (block >= block_count_) return StorageStatus::kOutOfRange;
  if (failing_) return StorageStatus::kIoError;
  return decode_block(raw(block), out, n);
}

StorageStatus FakeBlockStorage::write(std::uint32_t block, std::span<const std::uint8_t> payload) {
  ++writes;
  if (block >= block_count_) return StorageStatus::kOutOfRange;
  if (failing_) return StorageStatus::kIoError;
  if (fail_skip_ >= 0 && fail_skip_-- == 0) return StorageStatus::kIoError;
  std::vector<std::uint8_t> image(raw_block_size_);
  const StorageStatus st = encode_block(payload, image);
  if (st != StorageStatus::kOk) return st;
  const bool torn = tear_after_ >= 0 && tear_skip_-- == 0;  // the write the power cut hits
  auto dst = raw(block);
  std::fill(dst.begin(), dst.end(), kErasedByte);
  const std::size_t n = torn ? std::min(static_cast<std::size_t>(tear_after_), image.size()) : image.size();
  std::copy(image.begin(), image.begin() + static_cast<std::ptrdiff_t>(n), dst.begin());
  if (torn) tear_after_ = -1;
  return torn ? StorageStatus::kIoError : StorageStatus::kOk;
}

StorageStatus FakeBlockStorage::erase(std::uint32_t block) {
  ++erases;
  if (block >= block_count_) return StorageStatus::kOutOfRange;
  if (failing_) return StorageStatus::kIoError;
  auto dst = raw(block);
  std::fill(dst.begin(), dst.end(), kErasedByte);
  return StorageStatus::kOk;
}

void FakeBlockStorage::flip_bit(std::uint32_t block, std::size_t byte, int bit) {
  raw(block)[byte] ^= static_cast<std::uint8_t>(1u << bit);
}

}  // namespace dss::hal::fake
