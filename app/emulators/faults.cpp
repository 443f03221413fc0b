#include "emulators/faults.hpp"

#include <cstdint>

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
  // The copy loses at least its last three bytes (a line's last character and CR LF, a frame's
  // CRC byte and delimiter), so it never passes for the whole reply.
  if (reply.size() > 3 && roll(cfg_.noise_prefix, counters_.noise_prefixes)) {
    const std::uint8_t close = reply.back();
    const auto noise = wrong_baud_garbage(std::uniform_int_distribution<std::size_t>(4, 40)(rng_));
    out.insert(out.end(), noise.begin(), noise.end());
    out.push_back(close);
    const auto cut = static_cast<std::ptrdiff_t>(std::uniform_int_distribution<std::size_t>(1, reply.size() - 3)(rng_));
    out.insert(out.end(), reply.begin(), reply.begin() + cut);
    out.push_back(close);
  }
  std::size_t n = reply.size();
  if (n > 1 && roll(cfg_.truncate_reply, counters_.replies_truncated))
    n = std::uniform_int_distribution<std::size_t>(1, n - 1)(rng_);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> bit(0, 7);
  int budget = cfg_.max_byte_faults_per_reply > 0 ? cfg_.max_byte_faults_per_reply : INT32_MAX;
  for (std::size_t i = 0; i < n; ++i) {
    if (budget > 0 && cfg_.drop_byte > 0 && u(rng_) < cfg_.drop_byte) {
      --budget;
      ++counters_.bytes_dropped;
      continue;
    }
    std::uint8_t b = reply[i];
    if (budget > 0 && cfg_.flip_byte > 0 && u(rng_) < cfg_.flip_byte) {
      --budget;
      b = static_cast<std::uint8_t>(b ^ (1u << bit(rng_)));
      ++counters_.bytes_flipped;
    }
    out.push_back(b);
  }
  if (roll(cfg_.stall_reply, counters_.stalls)) extra_delay_us = cfg_.stall_us;
  return out;
}

}  // namespace dss::emu
