#include "hal/posix/file_block_storage.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <vector>

namespace dss::hal::posix {

FileBlockStorage::~FileBlockStorage() {
  if (fd_ >= 0) ::close(fd_);
}

StorageStatus FileBlockStorage::open(const std::string& path, std::uint32_t block_count,
                                     std::size_t raw_block_size) {
  if (raw_block_size <= kBlockOverhead || block_count == 0) return StorageStatus::kTooLarge;
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return StorageStatus::kIoError;
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  block_count_ = block_count;
  raw_block_size_ = raw_block_size;
  struct stat st {};
  ::fstat(fd_, &st);
  const auto want = static_cast<off_t>(block_count) * static_cast<off_t>(raw_block_size);
  if (st.st_size < want) {  // extend erased
    const std::vector<std::uint8_t> blank(raw_block_size, kErasedByte);
    for (std::uint32_t b = 0; b < block_count; ++b) {
      const auto at = static_cast<off_t>(b) * static_cast<off_t>(raw_block_size);
      if (at + static_cast<off_t>(raw_block_size) <= st.st_size) continue;
      if (put_raw(b, blank) != StorageStatus::kOk) return StorageStatus::kIoError;
    }
  }
  return StorageStatus::kOk;
}

StorageStatus FileBlockStorage::put_raw(std::uint32_t block, std::span<const std::uint8_t> raw) {
  const auto at = static_cast<off_t>(block) * static_cast<off_t>(raw_block_size_);
  if (::pwrite(fd_, raw.data(), raw.size(), at) != static_cast<ssize_t>(raw.size()))
    return StorageStatus::kIoError;
  return ::fdatasync(fd_) == 0 ? StorageStatus::kOk : StorageStatus::kIoError;
}

StorageStatus FileBlockStorage::read(std::uint32_t block, std::span<std::uint8_t> out,
                                     std::size_t& n) {
  if (block >= block_count_) return StorageStatus::kOutOfRange;
  if (fd_ < 0) return StorageStatus::kIoError;
  std::vector<std::uint8_t> raw(raw_block_size_);
  const auto at = static_cast<off_t>(block) * static_cast<off_t>(raw_block_size_);
  if (::pread(fd_, raw.data(), raw.size(), at) != static_cast<ssize_t>(raw.size()))
    return StorageStatus::kIoError;
  return decode_block(raw, out, n);
}

StorageStatus FileBlockStorage::write(std::uint32_t block, std::span<const std::uint8_t> payload) {
  if (block >= block_count_) return StorageStatus::kOutOfRange;
  if (fd_ < 0) return StorageStatus::kIoError;
  std::vector<std::uint8_t> raw(raw_block_size_);
  const StorageStatus st = encode_block(payload, raw);
  if (st != StorageStatus::kOk) return st;
  return put_raw(block, raw);
}

StorageStatus FileBlockStorage::erase(std::uint32_t block) {
  if (block >= block_count_) return StorageStatus::kOutOfRange;
  if (fd_ < 0) return StorageStatus::kIoError;
  const std::vector<std::uint8_t> blank(raw_block_size_, kErasedByte);
  return put_raw(block, blank);
}

}  // namespace dss::hal::posix
