#pragma once
// Block storage in a host file (the host's counterpart of the board's flash): `block_count`
// raw blocks of `raw_block_size` bytes in the layout of hal/block_storage.hpp. A missing file is
// created erased (all 0xFF).
#include <cstdint>
#include <span>
#include <string>

#include "hal/block_storage.hpp"

namespace dss::hal::posix {

class FileBlockStorage {
 public:
  FileBlockStorage() = default;
  FileBlockStorage(const FileBlockStorage&) = delete;
  FileBlockStorage& operator=(const FileBlockStorage&) = delete;
  ~FileBlockStorage();
  StorageStatus open(const std::string& path, std::uint32_t block_count, std::size_t raw_block_size);

  std::uint32_t block_count() const { return block_count_; }
  std::size_t payload_capacity() const { return raw_block_size_ - kBlockOverhead; }
  StorageStatus read(std::uint32_t block, std::span<std::uint8_t> out, std::size_t& n);
  StorageStatus write(std::uint32_t block, std::span<const std::uint8_t> payload);
  StorageStatus erase(std::uint32_t block);

 private:
  StorageStatus put_raw(std::uint32_t block, std::span<const std::uint8_t> raw);
  int fd_ = -1;
  std::uint32_t block_count_ = 0;
  std::size_t raw_block_size_ = kBlockOverhead;
};
static_assert(BlockStorage<FileBlockStorage>);

}  // namespace dss::hal::posix
