#include "hal/posix/lockstep.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dss::hal::posix {

namespace {

constexpr std::uint32_t kMagic = 0x4C535344;  // "DSSL" little-endian
// A channel carries at most this much per step: far more than any serial link moves in one
// step, small enough that a corrupted length cannot make the reader allocate without bound.
constexpr std::uint32_t kMaxChannelBytes = 1u << 20;

void put(std::vector<std::uint8_t>& out, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint64_t get(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

bool write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool read_all(int fd, std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

}  // namespace

bool write_lockstep(int fd, const LockstepMessage& m) {
  std::vector<std::uint8_t> out;
  put(out, kMagic, 4);
  put(out, m.now_us, 8);
  for (std::size_t c = 0; c < kLockChannels; ++c) {
    out.push_back(m.hang_up[c] ? 1 : 0);
    put(out, m.bytes[c].size(), 4);
    out.insert(out.end(), m.bytes[c].begin(), m.bytes[c].end());
  }
  return write_all(fd, out.data(), out.size());
}

LockstepStatus read_lockstep(int fd, LockstepMessage& m, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  int r = 0;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r == 0) return LockstepStatus::kTimeout;
  std::uint8_t head[12];
  if (r < 0 || !read_all(fd, head, sizeof head)) return LockstepStatus::kClosed;
  if (get(head, 4) != kMagic) return LockstepStatus::kBadMessage;
  m.now_us = get(head + 4, 8);
  for (std::size_t c = 0; c < kLockChannels; ++c) {
    std::uint8_t ch[5];
    if (!read_all(fd, ch, sizeof ch)) return LockstepStatus::kClosed;
    const auto n = static_cast<std::uint32_t>(get(ch + 1, 4));
    if (ch[0] > 1 || n > kMaxChannelBytes) return LockstepStatus::kBadMessage;
    m.hang_up[c] = ch[0] != 0;
    m.bytes[c].resize(n);
    if (n > 0 && !read_all(fd, m.bytes[c].data(), n)) return LockstepStatus::kClosed;
  }
  return LockstepStatus::kOk;
}

IoResult LockstepPort::read(std::span<std::uint8_t> rx) {
  if (hung_up_) {
    hung_up_ = false;
    return {IoStatus::kDisconnected, 0};
  }
  if (rx_.empty()) return {IoStatus::kNoData, 0};
  const std::size_t n = std::min(rx.size(), rx_.size());
  std::copy(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(n), rx.begin());
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(n));
  return {IoStatus::kOk, n};
}

IoResult LockstepPort::write(std::span<const std::uint8_t> tx) {
  tx_.insert(tx_.end(), tx.begin(), tx.end());
  return {IoStatus::kOk, tx.size()};
}

std::vector<std::uint8_t> LockstepPort::take_written() {
  std::vector<std::uint8_t> out;
  out.swap(tx_);
  return out;
}

}  // namespace dss::hal::posix
