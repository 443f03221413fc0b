#include "tools/stream_reader.hpp"

#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "tools/interrupt.hpp"

namespace dss::tools {

namespace {

constexpr useconds_t kFollowPollUs = 100'000;  // how often the end of a followed stream is read again

}  // namespace

bool make_raw_if_tty(int fd, std::string& error) {
  if (!::isatty(fd)) return true;
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    error = std::strerror(errno);
    return false;
  }
  const speed_t in = cfgetispeed(&t), out = cfgetospeed(&t);
  cfmakeraw(&t);
  cfsetispeed(&t, in);
  cfsetospeed(&t, out);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    error = std::strerror(errno);
    return false;
  }
  return true;
}

StreamEnd read_stream(int fd, bool follow,
                      const std::function<void(const std::uint8_t*, std::size_t)>& on_bytes,
                      std::string& error) {
  if (follow) catch_interrupts();
  std::uint8_t buf[4096];
  for (;;) {
    if (follow && interrupted()) return StreamEnd::kInterrupted;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      on_bytes(buf, static_cast<std::size_t>(n));
    } else if (n == 0) {
      if (!follow) return StreamEnd::kEndOfStream;
      ::usleep(kFollowPollUs);  // interrupted sleeps end early; the flag is checked above
    } else if (errno != EINTR && errno != EAGAIN) {
      error = std::strerror(errno);
      return StreamEnd::kError;
    } else if (errno == EAGAIN) {
      ::usleep(kFollowPollUs);
    }
  }
}

}  // namespace dss::tools
