#pragma once
// Non-blocking byte stream over a POSIX file descriptor (tty, pty master, socket): the common
// part of the posix serial backends. read/write never block (the fd is O_NONBLOCK); EAGAIN maps
// to kNoData / kWouldBlock, end-of-file, EIO (pty hung up), ECONNRESET, EPIPE, ENXIO, ENODEV
// (USB tty unplugged) to kDisconnected. The fd is closed on disconnect; the owning class may
// reopen it (see TtyPort, TcpClientPort).
#include <cstdint>
#include <span>

#include "hal/serial_port.hpp"

namespace dss::hal::posix {

class FdPort {
 public:
  FdPort() = default;
  FdPort(const FdPort&) = delete;
  FdPort& operator=(const FdPort&) = delete;
  virtual ~FdPort();

  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  void discard_input();

  int fd() const { return fd_; }
  bool is_open() const { return fd_ >= 0; }
  void close();
  // Takes ownership of an open fd and makes it non-blocking.
  void adopt(int fd);
  // errno of the last failure (0 when none), for messages.
  int last_errno() const { return last_errno_; }

 protected:
  void set_errno(int e) { last_errno_ = e; }
  // Called when an operation finds the fd closed: return true if it was reopened.
  virtual bool try_reopen() { return false; }
  virtual void on_disconnect() {}

 private:
  IoResult fail(int err);
  int fd_ = -1;
  int last_errno_ = 0;
};

// Monotonic clock in microseconds (CLOCK_MONOTONIC), satisfies hal::MonotonicClock.
class PosixClock {
 public:
  std::uint64_t now_us() const;
};

}  // namespace dss::hal::posix
