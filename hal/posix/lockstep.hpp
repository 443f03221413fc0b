#pragma once
// Lockstep virtual time between `dss hil` and dss-firmware-host (docs/hil.md, "Lockstep"): both
// advance in one simulated clock, as ArduPilot's SITL does, so a run is a pure function of its
// seed and options whatever the load on the machine. Over one stream socket (a socketpair):
//   dss hil  -> firmware: STEP  {now_us, per channel: hang-up flag, the bytes sent to it}
//   firmware -> dss hil:  REPLY {now_us, per channel: the bytes it wrote during that step}
// The firmware runs exactly one superloop step per STEP at the clock time given, so what it reads
// in a step is exactly what the emulators wrote before it, never what the kernel happened to
// deliver by then. Channels: tracker, inclinometer, fix/command link, NMEA.
#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <utility>
#include <vector>

#include "hal/clock.hpp"
#include "hal/serial_port.hpp"

namespace dss::hal::posix {

enum LockstepChannel : std::size_t { kLockTracker, kLockInclinometer, kLockLink, kLockNmea, kLockChannels };

struct LockstepMessage {
  std::uint64_t now_us = 0;
  std::array<std::vector<std::uint8_t>, kLockChannels> bytes;
  std::array<bool, kLockChannels> hang_up{};  // STEP only: the peer hung up this channel
};

enum class LockstepStatus : std::uint8_t { kOk, kClosed, kTimeout, kBadMessage };

// Blocking whole-message I/O on `fd`. read_lockstep waits at most timeout_ms for the message to
// begin (a hung peer is reported, not waited for forever).
bool write_lockstep(int fd, const LockstepMessage& m);
LockstepStatus read_lockstep(int fd, LockstepMessage& m, int timeout_ms);

// One end of a lockstep channel as a serial port: read() hands out the bytes the last message
// brought, write() collects the bytes for the next one. A hang-up makes the next read report
// kDisconnected once and drops what was in flight, as a reset socket does.
class LockstepPort {
 public:
  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  IoStatus configure(const LineSettings&) { return IoStatus::kOk; }
  void discard_input() { rx_.clear(); }

  void deliver(std::span<const std::uint8_t> bytes) { rx_.insert(rx_.end(), bytes.begin(), bytes.end()); }
  std::vector<std::uint8_t> take_written();
  // This end hangs up: the peer is told with the next message.
  void hang_up() {
    lose_connection();
    tell_peer_ = true;
  }
  // The peer hung up (or this end did).
  void lose_connection() {
    rx_.clear();
    tx_.clear();
    hung_up_ = true;
  }
  bool take_hang_up() { return std::exchange(tell_peer_, false); }
  bool hang_up_pending() const { return tell_peer_; }

 private:
  std::deque<std::uint8_t> rx_;
  std::vector<std::uint8_t> tx_;
  bool hung_up_ = false, tell_peer_ = false;
};
static_assert(SerialPort<LockstepPort>);

// The simulated clock: set by the lockstep master, read by everyone.
class VirtualClock {
 public:
  std::uint64_t now_us() const { return now_us_; }
  void set_us(std::uint64_t t) { now_us_ = t; }

 private:
  std::uint64_t now_us_ = 0;
};
static_assert(MonotonicClock<VirtualClock>);

}  // namespace dss::hal::posix
