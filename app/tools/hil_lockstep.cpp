#include "tools/hil_lockstep.hpp"

#include <sys/socket.h>
#include <unistd.h>

namespace dss::tools {

using namespace hal::posix;

HilLockstep::HilLockstep(std::uint64_t step_us) : step_us_(step_us) {
  for (std::size_t c = 0; c < kLockChannels; ++c) io_[c] = std::make_unique<hal::SerialPortAdapter<LockstepPort>>(ports_[c]);
}

HilLockstep::~HilLockstep() {
  close();
  firmware_started();
}

bool HilLockstep::open() { return ::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fd_) == 0; }

void HilLockstep::firmware_started() {
  if (fd_[1] >= 0) ::close(fd_[1]);
  fd_[1] = -1;
}

void HilLockstep::close() {
  if (fd_[0] >= 0) ::close(fd_[0]);
  fd_[0] = -1;
}

LockstepStatus HilLockstep::step() {
  if (fd_[0] < 0) return LockstepStatus::kClosed;
  out_.now_us = now_us_;
  for (std::size_t c = 0; c < kLockChannels; ++c) {
    out_.bytes[c] = ports_[c].take_written();
    out_.hang_up[c] = ports_[c].take_hang_up();
  }
  if (!write_lockstep(fd_[0], out_)) return LockstepStatus::kClosed;
  const LockstepStatus st = read_lockstep(fd_[0], in_, kStepWallTimeoutMs);
  if (st != LockstepStatus::kOk) return st;
  if (in_.now_us != now_us_) return LockstepStatus::kBadMessage;
  for (std::size_t c = 0; c < kLockChannels; ++c) ports_[c].deliver(in_.bytes[c]);
  now_us_ += step_us_;
  return LockstepStatus::kOk;
}

}  // namespace dss::tools
