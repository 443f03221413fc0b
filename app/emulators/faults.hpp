#pragma once
// Fault injection on an emulated sensor's wire (device -> host), seeded and reproducible:
// dropped and flipped bytes, truncated replies, stalls, ignored requests, bursts of the garbage a
// wrong-baud link produces, garbage lines and truncated copies ahead of a reply, NAKs (tracker) and
// disconnects. Every fault injected is counted, so a
// test can check that the driver reported each one.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace dss::emu {

struct FaultConfig {
  double drop_byte = 0.0;        // per byte
  double flip_byte = 0.0;        // per byte: one random bit
  double truncate_reply = 0.0;   // per reply: cut at a random point
  double garbage_reply = 0.0;    // per reply: 4-40 bytes of wrong-baud garbage before it
  // per reply: a garbage line and a truncated copy of the reply before it, each closed with the
  // reply's last byte (LF of a text line, the delimiter of a frame): what a noisy line and a unit
  // reset mid-reply produce
  double noise_prefix = 0.0;
  double stall_reply = 0.0;      // per reply: held back stall_us
  std::uint64_t stall_us = 1'000'000;
  double ignore_request = 0.0;   // per request: never answered
  double nak_reply = 0.0;        // per request (tracker): answered with a NAK
  double disconnect_reply = 0.0; // per reply: hang up instead of answering
  int max_byte_faults_per_reply = 0;  // cap on drops + flips in one reply (0: none)
  std::uint64_t seed = 7;

  bool any() const {
    return drop_byte > 0 || flip_byte > 0 || truncate_reply > 0 || garbage_reply > 0 || noise_prefix > 0 ||
           stall_reply > 0 || ignore_request > 0 || nak_reply > 0 || disconnect_reply > 0;
  }
};

struct FaultCounters {
  std::uint32_t bytes_dropped = 0;
  std::uint32_t bytes_flipped = 0;
  std::uint32_t replies_truncated = 0;
  std::uint32_t garbage_bursts = 0;
  std::uint32_t noise_prefixes = 0;
  std::uint32_t stalls = 0;
  std::uint32_t requests_ignored = 0;
  std::uint32_t naks = 0;
  std::uint32_t disconnects = 0;
};

class FaultInjector {
 public:
  explicit FaultInjector(const FaultConfig& cfg) : cfg_(cfg), rng_(cfg.seed) {}

  bool ignore_request() { return roll(cfg_.ignore_request, counters_.requests_ignored); }
  bool nak_request() { return roll(cfg_.nak_reply, counters_.naks); }
  bool disconnect_now() { return roll(cfg_.disconnect_reply, counters_.disconnects); }
  // The bytes that actually go on the wire for `reply`, and the extra delay before them.
  std::vector<std::uint8_t> corrupt(std::span<const std::uint8_t> reply, std::uint64_t& extra_delay_us);
  // Garbage as a receiver at the wrong baud sees it: runs of 0x00, 0xFF, 0x80, 0xF8 and noise.
  std::vector<std::uint8_t> wrong_baud_garbage(std::size_t n);

  const FaultCounters& counters() const { return counters_; }
  const FaultConfig& config() const { return cfg_; }

 private:
  bool roll(double p, std::uint32_t& counter) {
    if (p <= 0.0) return false;
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) >= p) return false;
    ++counter;
    return true;
  }
  FaultConfig cfg_;
  std::mt19937_64 rng_;
  FaultCounters counters_{};
};

}  // namespace dss::emu
