#pragma once
// `dss hil --host` in lockstep (docs/hil.md): dss hil owns the simulated clock; the emulators,
// the command sender and the fix decoder talk to the host build through the four channels of
// one lockstep socket (hal/posix/lockstep.hpp), and step() lets the firmware run exactly one
// superloop step at the current simulated time before the clock moves on by one step.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "hal/posix/lockstep.hpp"

namespace dss::tools {

class HilLockstep {
 public:
  // The simulated clock starts here (a non-zero uptime, as after a boot) and moves by step_us.
  static constexpr std::uint64_t kStartUs = 1'000'000;
  // A firmware step that takes longer than this on the wall clock is a hung firmware.
  static constexpr int kStepWallTimeoutMs = 20'000;

  explicit HilLockstep(std::uint64_t step_us);
  ~HilLockstep();
  HilLockstep(const HilLockstep&) = delete;
  HilLockstep& operator=(const HilLockstep&) = delete;

  // False (with errno set) when the socket pair cannot be made.
  bool open();
  // The end the firmware gets (as its --lockstep-fd); closed here once it has been handed over.
  int firmware_fd() const { return fd_[1]; }
  void firmware_started();

  hal::ISerialPort& port(hal::posix::LockstepChannel c) { return *io_[c]; }
  // Two hang-ups before the firmware's next step reach it as one (a line cannot drop twice in
  // one step); counted, so that a soak can account for every injected disconnect.
  void hang_up(hal::posix::LockstepChannel c) {
    if (ports_[c].hang_up_pending()) ++merged_hang_ups_[c];
    ports_[c].hang_up();
  }
  std::uint32_t merged_hang_ups(hal::posix::LockstepChannel c) const { return merged_hang_ups_[c]; }
  std::uint64_t now_us() const { return now_us_; }

  // Sends what was written on every channel, lets the firmware step at now_us(), hands its output
  // to the channels' readers and advances the clock. Not kOk: the firmware is gone or hung.
  hal::posix::LockstepStatus step();
  // Closes our end: the firmware sees the end of the run and exits.
  void close();

 private:
  std::uint64_t step_us_;
  std::uint64_t now_us_ = kStartUs;
  int fd_[2] = {-1, -1};
  std::array<hal::posix::LockstepPort, hal::posix::kLockChannels> ports_;
  std::array<std::unique_ptr<hal::SerialPortAdapter<hal::posix::LockstepPort>>, hal::posix::kLockChannels> io_;
  hal::posix::LockstepMessage out_, in_;
  std::array<std::uint32_t, hal::posix::kLockChannels> merged_hang_ups_{};
};

}  // namespace dss::tools
