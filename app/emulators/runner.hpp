#pragma once
// Connects an emulated Device to a byte stream (pty master or TCP server, any hal::ISerialPort),
// moving host bytes in and due replies out through the FaultInjector. A serial link is a queue:
// a stalled reply holds back everything behind it. step() never blocks; run() loops until told
// to stop (for a thread or a CLI main).
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "emulators/device.hpp"
#include "emulators/faults.hpp"
#include "hal/serial_port.hpp"

namespace dss::emu {

class Runner {
 public:
  Runner(Device& device, hal::ISerialPort& port, const FaultConfig& faults)
      : device_(device), port_(port), faults_(faults) {
    device_.faults = &faults_;
  }

  // Transport-specific hang-up (PtyMaster::hang_up, TcpServerPort::drop_client).
  std::function<void()> hang_up;

  void step(std::uint64_t now_us);
  void run(const std::atomic<bool>& stop, std::uint64_t idle_sleep_us = 200);

  const FaultCounters& faults() const { return faults_.counters(); }
  std::uint64_t bytes_in() const { return bytes_in_; }
  std::uint64_t bytes_out() const { return bytes_out_; }

 private:
  Device& device_;
  hal::ISerialPort& port_;
  FaultInjector faults_;
  std::vector<std::uint8_t> tx_;
  std::size_t tx_off_ = 0;
  std::uint64_t tx_release_us_ = 0;
  std::uint64_t bytes_in_ = 0, bytes_out_ = 0;
};

}  // namespace dss::emu
