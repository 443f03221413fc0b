#include "emulators/faults.hpp"

namespace dss::emu {

std::vector<std::uint8_t> FaultInjector::wrong_baud_garbage(std::size_t n) {
  static constexpr std::uint8_t kTypical[] = {0x00, 0xFF, 0x80, 0xF8, 0xFE, 0xE0, 0xC0, 0x0A};
  std::uniform_int_distribution<int> pick(0, 15);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) {
    const int k = pick(rng_);
    b = k < 8 ? kTypical[k] : static_cast<std::uint8_t>(byte(rng_));
  }
  return out;
}

std::vector<std::uint8_t> FaultInjector::corrupt(std::span<const std::uint8_t> reply,
                                                 std::uint64_t& extra_delay_us) {
  extra_delay_us = 0;
  std::vector<std::uint8_t> out;
  if (roll(cfg_.garbage_reply, counters_.garbage_bursts)) {
    out = wrong_baud_garbage(std::uniform_int_distribution<std::size_t>(4, 40)(rng_));
  }
  std::size_t n = reply.size();
  if (n > 1 && roll(cfg_.truncate_reply, counters_.replies_truncated))
    n = std::uniform_int_distribution<std::size_t>(1, n - 1)(rng_);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> bit(0, 7);
  for (std::size_t i = 0; i < n; ++i) {
    if (cfg_.drop_byte > 0 && u(rng_) < cfg_.drop_byte) {
      ++counters_.bytes_dropped;
      continue;
    }
    std::uint8_t b = reply[i];
    if (cfg_.flip_byte > 0 && u(rng_) < cfg_.flip_byte) {
      b = static_cast<std::uint8_t>(b ^ (1u << bit(rng_)));
      ++counters_.bytes_flipped;
    }
    out.push_back(b);
  }
  if (roll(cfg_.stall_reply, counters_.stalls)) extra_delay_us = cfg_.stall_us;
  return out;
}

}  // namespace dss::emu
