#pragma once
// In-memory block storage for unit tests (host only). Stores raw blocks in the layout of
// hal/block_storage.hpp (the same bytes a real medium holds) and lets a test damage them:
// flip a bit, tear the next write after k bytes (power failure mid-write), or fail the medium.
// Records the number of reads, writes and erases.
#include <cstdint>
#include <span>
#include <vector>

#include "hal/block_storage.hpp"

namespace dss::hal::fake {

class FakeBlockStorage {
 public:
  FakeBlockStorage(std::uint32_t block_count, std::size_t raw_block_size);

  // hal::BlockStorage
  std::uint32_t block_count() const { return block_count_; }
  std::size_t payload_capacity() const { return raw_block_size_ - kBlockOverhead; }
  StorageStatus read(std::uint32_t block, std::span<std::uint8_t> out, std::size_t& n);
  StorageStatus write(std::uint32_t block, std::span<const std::uint8_t> payload);
  StorageStatus erase(std::uint32_t block);

  // Faults.
  void flip_bit(std::uint32_t block, std::size_t byte, int bit);
  // The power fails `bytes_written` bytes into a write: the next one, or the one after
  // `writes_first` more complete writes.
  void tear_next_write(std::size_t bytes_written, int writes_first = 0) {
    tear_after_ = static_cast<long>(bytes_written);
    tear_skip_ = writes_first;
  }
  void set_failing(bool failing) { failing_ = failing; }
  // The write after `writes_first` complete ones fails cleanly: kIoError, the medium untouched.
  void fail_next_write(int writes_first = 0) { fail_skip_ = writes_first; }
  std::span<std::uint8_t> raw(std::uint32_t block);

  // Recording.
  int reads = 0, writes = 0, erases = 0;

 private:
  std::uint32_t block_count_;
  std::size_t raw_block_size_;
  std::vector<std::uint8_t> mem_;
  long tear_after_ = -1;
  int tear_skip_ = 0;
  int fail_skip_ = -1;
  bool failing_ = false;
};
static_assert(BlockStorage<FakeBlockStorage>);

}  // namespace dss::hal::fake
