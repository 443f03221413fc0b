#pragma once
// Test harness: a driver on a FakeSerialPort whose other end is an emulated Device, on a fake
// clock. Every byte the driver writes reaches the device at once; the device's replies reach the
// driver's receive queue when due (through the same FaultInjector the pty runner uses).
#include "emulators/device.hpp"
#include "emulators/faults.hpp"
#include "hal/fake/fake_serial_port.hpp"

namespace dss::test {

struct FakeLink {
  hal::fake::FakeSerialPort port;
  hal::fake::FakeClock clock;
  emu::Device& device;
  emu::FaultInjector faults;

  FakeLink(emu::Device& d, const emu::FaultConfig& f = {}) : device(d), faults(f) {
    device.faults = &faults;
    port.responder = [this](std::span<const std::uint8_t> bytes) {
      for (std::uint8_t b : bytes) device.on_byte(b, clock.now_us());
    };
  }

  // Releases due replies into the driver's receive queue.
  void pump() {
    device.tick(clock.now_us());
    while (!device.outbox.empty() && device.outbox.front().due_us <= clock.now_us()) {
      emu::PendingReply r = std::move(device.outbox.front());
      device.outbox.pop_front();
      if (r.reading) ++device.readings_sent;
      std::uint64_t delay = 0;
      const auto bytes = faults.corrupt(r.bytes, delay);
      port.push_rx(bytes);
    }
  }

  // Runs `driver.poll` every step_us for duration_us of fake time; calls on_event for each event.
  template <typename Driver, typename F>
  void run(Driver& driver, std::uint64_t duration_us, std::uint64_t step_us, F&& on_event) {
    const std::uint64_t end = clock.now_us() + duration_us;
    while (clock.now_us() < end) {
      pump();
      on_event(driver.poll(clock.now_us()));
      clock.advance_us(step_us);
    }
  }
};

}  // namespace dss::test
