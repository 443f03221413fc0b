#include "hal/posix/pty_pair.hpp"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <asm/termbits.h>

namespace dss::hal::posix {

namespace {
bool make_raw(int fd) {
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                      IXON | IXOFF | IXANY);
  t.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB);
  t.c_cflag |= CS8 | CREAD | CLOCAL;
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  return ::ioctl(fd, TCSETS2, &t) == 0;
}
}  // namespace

IoStatus PtyMaster::open() {
  hang_up();
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (m < 0) return IoStatus::kError;
  char name[128];
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0 || ::ptsname_r(m, name, sizeof name) != 0) {
    ::close(m);
    return IoStatus::kError;
  }
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s < 0 || !make_raw(s)) {
    if (s >= 0) ::close(s);
    ::close(m);
    return IoStatus::kError;
  }
  slave_keepalive_fd_ = s;
  slave_path_ = name;
  adopt(m);
  return IoStatus::kOk;
}

void PtyMaster::hang_up() {
  close();
  if (slave_keepalive_fd_ >= 0) ::close(slave_keepalive_fd_);
  slave_keepalive_fd_ = -1;
}

PtyMaster::~PtyMaster() { hang_up(); }

}  // namespace dss::hal::posix
