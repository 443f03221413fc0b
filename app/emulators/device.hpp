#pragma once
// An emulated sensor as a pure byte machine: bytes from the host in, timed replies out. The
// runner (runner.hpp) connects it to a pty or TCP socket and applies the wire faults.
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "emulators/faults.hpp"

namespace dss::emu {

struct PendingReply {
  std::vector<std::uint8_t> bytes;
  std::uint64_t due_us = 0;
  bool reading = false;  // carries a sensor reading (counted in readings_sent when it leaves)
};

class Device {
 public:
  virtual ~Device() = default;
  virtual void on_byte(std::uint8_t b, std::uint64_t now_us) = 0;
  // Periodic work (continuous output); default nothing.
  virtual void tick(std::uint64_t) {}

  std::deque<PendingReply> outbox;
  FaultInjector* faults = nullptr;   // set by the runner (request-level faults)
  std::uint32_t requests = 0;        // well-formed requests received
  std::uint32_t readings_sent = 0;   // readings that left the device (before wire faults)

  // UTC of a monotonic time: the scene's t0 at the first byte, then real time.
  std::int64_t utc_us(std::uint64_t now_us, std::int64_t t0_utc_us) {
    if (!clock_started_) start_us_ = now_us, clock_started_ = true;
    return t0_utc_us + static_cast<std::int64_t>(now_us - start_us_);
  }

 private:
  std::uint64_t start_us_ = 0;
  bool clock_started_ = false;
};

}  // namespace dss::emu
