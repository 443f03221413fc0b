// libFuzzer target: the whole polled Tuff Tilt driver (start-up, polling, retries) on a fake
// port and clock, fed arbitrary reply bytes and time steps. Invariant: the accounting identity.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/fake/fake_serial_port.hpp"
#include "tufftilt/d801_driver.hpp"

using namespace dss;
using namespace dss::tufftilt;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  hal::fake::FakeSerialPort port;
  D801Config cfg;
  cfg.format = data[0] & 1 ? D801Format::kXdr : D801Format::kSim;
  cfg.startup_gap_us = 1000;
  cfg.timeout_us = 10'000;
  cfg.period_us = 2000;
  cfg.max_retries = data[0] >> 6;
  D801Driver<hal::fake::FakeSerialPort> drv(port, cfg);
  std::uint64_t now = 0;
  std::size_t i = 1;
  while (i < size) {
    const std::size_t len = std::min<std::size_t>(data[i] % 96, size - i - 1);
    port.push_rx(std::span<const std::uint8_t>(data + i + 1, len));
    if (data[i] & 0x80) port.set_disconnected((data[i] & 0x40) != 0);
    i += 1 + len;
    now += 500u * (len % 16);
    drv.poll(now);
    port.take_tx();
    const D801DriverCounters c = drv.counters();
    if (c.requests != c.readings + c.lost + (drv.busy() ? 1u : 0u)) std::abort();
  }
  return 0;
}
