#include "hal/posix/fd_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <asm/termbits.h>

namespace dss::hal::posix {

FdPort::~FdPort() { close(); }

void FdPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void FdPort::adopt(int fd) {
  close();
  fd_ = fd;
  if (fd_ >= 0) {
    const int flags = ::fcntl(fd_, F_GETFL);
    ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  }
}

IoResult FdPort::fail(int err) {
  last_errno_ = err;
  switch (err) {
    case EIO: case ENXIO: case ENODEV: case ECONNRESET: case EPIPE: case ENOTCONN:
    case ESHUTDOWN: case EBADF: case ENOENT:
      close();
      on_disconnect();
      return {IoStatus::kDisconnected, 0};
    default:
      return {IoStatus::kError, 0};
  }
}

IoResult FdPort::read(std::span<std::uint8_t> rx) {
  if (fd_ < 0 && !try_reopen()) return {IoStatus::kDisconnected, 0};
  if (rx.empty()) return {IoStatus::kOk, 0};
  for (;;) {
    const ssize_t n = ::read(fd_, rx.data(), rx.size());
    if (n > 0) return {IoStatus::kOk, static_cast<std::size_t>(n)};
    if (n == 0) return fail(EIO);  // end of file: the other end hung up
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::kNoData, 0};
    return fail(errno);
  }
}

IoResult FdPort::write(std::span<const std::uint8_t> tx) {
  if (fd_ < 0 && !try_reopen()) return {IoStatus::kDisconnected, 0};
  if (tx.empty()) return {IoStatus::kOk, 0};
  for (;;) {
    const ssize_t n = ::write(fd_, tx.data(), tx.size());
    if (n > 0) return {IoStatus::kOk, static_cast<std::size_t>(n)};
    if (n < 0 && errno == EINTR) continue;
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::kWouldBlock, 0};
    return fail(errno);
  }
}

void FdPort::discard_input() {
  if (fd_ < 0) return;
  if (::ioctl(fd_, TCFLSH, TCIFLUSH) == 0) return;
  // Not a tty (socket): drain what is there.
  std::uint8_t buf[256];
  while (::read(fd_, buf, sizeof buf) > 0) {
  }
}

std::uint64_t PosixClock::now_us() const {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

}  // namespace dss::hal::posix
