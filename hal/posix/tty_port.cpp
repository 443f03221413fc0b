// termios2 (<asm/termbits.h>) instead of <termios.h>: it carries the baud as a number (BOTHER),
// so rates like 250000 or 921600 on any driver, and odd ones on FTDI/CP210x, need no table.
#include "hal/posix/tty_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <asm/termbits.h>

namespace dss::hal::posix {

namespace {
std::uint64_t monotonic_us() { return PosixClock{}.now_us(); }
}  // namespace

IoStatus TtyPort::apply(int fd, const LineSettings& s) {
  if (s.baud == 0 || s.data_bits < 5 || s.data_bits > 8) return IoStatus::kInvalidArgument;
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return IoStatus::kUnsupported;  // not a tty
  // Raw: no input mapping, no output processing, no echo, no signals, no canonical lines.
  t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                      IXON | IXOFF | IXANY | INPCK);
  t.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS | CBAUD |
                                      (CBAUD << IBSHIFT));
  static constexpr tcflag_t kSize[4] = {CS5, CS6, CS7, CS8};
  t.c_cflag |= kSize[s.data_bits - 5] | CREAD | CLOCAL | BOTHER | (BOTHER << IBSHIFT);
  if (s.parity != Parity::kNone) t.c_cflag |= PARENB | INPCK;
  if (s.parity == Parity::kOdd) t.c_cflag |= PARODD;
  if (s.stop_bits == StopBits::kTwo) t.c_cflag |= CSTOPB;
  if (s.flow == FlowControl::kRtsCts) t.c_cflag |= CRTSCTS;
  t.c_ispeed = s.baud;
  t.c_ospeed = s.baud;
  // VMIN 1 with O_NONBLOCK: no data is EAGAIN, and a read of 0 really is a hang-up (with VMIN 0
  // the tty would return 0 for "nothing yet" too).
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  if (::ioctl(fd, TCSETS2, &t) != 0) return IoStatus::kUnsupported;
  termios2 back{};
  if (::ioctl(fd, TCGETS2, &back) != 0) return IoStatus::kError;
  actual_baud_ = back.c_ospeed;
  return IoStatus::kOk;
}

IoStatus TtyPort::open(const std::string& path, const LineSettings& settings) {
  path_ = path;
  settings_ = settings;
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    set_errno(errno);
    return IoStatus::kDisconnected;
  }
  const IoStatus st = apply(fd, settings);
  if (st != IoStatus::kOk) {
    ::close(fd);
    return st;
  }
  adopt(fd);
  return IoStatus::kOk;
}

IoStatus TtyPort::configure(const LineSettings& settings) {
  if (!is_open()) {
    settings_ = settings;  // applied on reopen
    return IoStatus::kDisconnected;
  }
  const IoStatus st = apply(fd(), settings);
  if (st == IoStatus::kOk) settings_ = settings;
  return st;
}

bool TtyPort::try_reopen() {
  if (path_.empty()) return false;
  const std::uint64_t now = monotonic_us();
  if (last_attempt_us_ != 0 && now - last_attempt_us_ < reopen_interval_us) return false;
  last_attempt_us_ = now;
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  if (apply(fd, settings_) != IoStatus::kOk) {
    ::close(fd);
    return false;
  }
  adopt(fd);
  ++reconnects_;
  return true;
}

}  // namespace dss::hal::posix
