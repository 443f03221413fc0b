// libFuzzer target: the whole polled ST-16RT driver on a fake port and clock. The input drives
// time steps and the bytes the "tracker" sends; with the first bit set those bytes are wrapped in
// valid NSP frames addressed to the host with the current B bit, so the fuzzer reaches the
// fragment reassembly and the result decoder. Invariants: the accounting identity holds at every
// step, and a delivered result passes its own checks.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "hal/fake/fake_serial_port.hpp"
#include "st16rt/st16rt_driver.hpp"

using namespace dss;
using namespace dss::st16rt;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const bool framed = data[0] & 1;
  hal::fake::FakeSerialPort port;
  St16Config cfg;
  cfg.timeout_us = 20'000;
  cfg.period_us = 10'000;
  cfg.max_retries = data[0] >> 6;
  St16Driver<hal::fake::FakeSerialPort> drv(port, cfg);
  std::uint64_t now = 0;
  NspParser sniff;  // reads the driver's requests to learn the B bit
  bool b = false;
  std::size_t i = 1;
  while (i < size) {
    const std::size_t len = std::min<std::size_t>(data[i] % 64, size - i - 1);
    const std::uint8_t* chunk = data + i + 1;
    i += 1 + len;
    for (std::uint8_t x : port.take_tx())
      if (sniff.push(x) == NspEvent::kFrame) b = sniff.frame().b_bit();
    if (framed && len > 0) {
      // chunk[0]: control flags (final, ack, B flip); the rest: fragment index + data.
      const std::uint8_t ctrl = static_cast<std::uint8_t>((chunk[0] & wire::kCtrlPollFinal) |
                                                          ((b != ((chunk[0] & 2) != 0)) ? wire::kCtrlB : 0) |
                                                          (chunk[0] & 4 ? 0 : wire::kCtrlAck) | 0x07);
      std::uint8_t frame[wire::kMaxEncodedFrame];
      const std::size_t n = nsp_encode(cfg.host_address, cfg.tracker_address, ctrl,
                                       std::span<const std::uint8_t>(chunk + 1, len - 1), frame);
      port.push_rx(std::span<const std::uint8_t>(frame, n));
    } else {
      port.push_rx(std::span<const std::uint8_t>(chunk, len));
    }
    now += 1000u * (len % 8);
    const St16Event e = drv.poll(now);
    const St16Counters c = drv.counters();
    if (c.requests != c.results + c.lost + (drv.busy() ? 1u : 0u)) std::abort();
    if (e == St16Event::kResult) {
      const TrackerResult& r = drv.result();
      if (r.n_stars > wire::kMaxResultStars) std::abort();
      for (std::size_t k = 0; k < r.n_stars; ++k) {
        const auto& v = r.stars[k].v_s;
        if (std::fabs(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - 1.0) > 1e-4) std::abort();
      }
    }
  }
  return 0;
}
