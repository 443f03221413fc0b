// Readings delivered against byte-error rate: both drivers against their emulators on a fake
// link (test/drivers/fake_link.hpp) with the emulators' fault injection, every byte of every reply
// flipped (one random bit) or dropped with probability rate/2 each. Each delivered reading is
// checked against the log of what the emulator sent: a reading that matches none in order is
// counted as wrong. One JSON line per sensor and rate on stdout; scripts/noise-sweep plots them.
//
// Usage: dss_noise_sweep [--requests N] [--seed S] RATE...
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "emulators/st16_device.hpp"
#include "emulators/tilt_device.hpp"
#include "fake_link.hpp"
#include "st16rt/st16rt_driver.hpp"
#include "tufftilt/d801_driver.hpp"

namespace {

using namespace dss;

struct Outcome {
  std::uint32_t requests = 0, delivered = 0, lost = 0, wrong = 0, retries = 0;
  std::uint64_t bytes_faulted = 0;
};

emu::FaultConfig byte_faults(double rate, std::uint64_t seed) {
  emu::FaultConfig f;
  f.flip_byte = rate / 2;
  f.drop_byte = rate / 2;
  f.seed = seed;
  return f;
}

bool same(const emu::SentTilt& s, const tufftilt::D801Reading& r) {
  return s.x_deg == r.x_deg && s.y_deg == r.y_deg && s.temp_c == r.temp_c;
}

// The result as the wire carries it (star vectors and magnitudes in single precision).
st16rt::TrackerResult as_sent(const st16rt::TrackerResult& r) {
  std::array<std::uint8_t, st16rt::wire::kMaxResultBytes> rec{};
  const std::size_t n = st16rt::encode_result(r, rec);
  st16rt::TrackerResult out;
  st16rt::decode_result(std::span<const std::uint8_t>(rec.data(), n), out);
  return out;
}

bool same(const st16rt::TrackerResult& sent, const st16rt::TrackerResult& r) {
  const st16rt::TrackerResult s = as_sent(sent);
  if (s.frame_counter != r.frame_counter || s.t_exposure_us != r.t_exposure_us ||
      s.exposure_us != r.exposure_us || s.attitude_valid != r.attitude_valid || s.q_si != r.q_si ||
      s.n_stars != r.n_stars)
    return false;
  for (std::size_t i = 0; i < s.n_stars; ++i)
    if (s.stars[i].id != r.stars[i].id || s.stars[i].v_s != r.stars[i].v_s || s.stars[i].mag != r.stars[i].mag)
      return false;
  return true;
}

// Delivered readings come in the order sent; a reading equal to none from `next` on is wrong.
template <typename Log, typename Reading>
bool match_in_order(const Log& log, const Reading& got, std::size_t& next) {
  for (std::size_t j = next; j < log.size(); ++j)
    if (same(log[j], got)) {
      next = j + 1;
      return true;
    }
  return false;
}

template <typename Counters>
void finish(Outcome& o, const Counters& c, std::uint32_t delivered, const emu::FaultCounters& f) {
  o.requests = c.requests;
  o.delivered = delivered;
  o.lost = c.lost;
  o.retries = c.retries;
  o.bytes_faulted = f.bytes_dropped + f.bytes_flipped;
}

Outcome sweep_tilt(double rate, std::uint32_t requests, std::uint64_t seed) {
  emu::SceneConfig sc;
  sc.seed = seed;
  sc.sigma_incl_arcsec = 20.0;  // every reading different, so a wrong one cannot pass for another
  sc.temp_drift_c_per_s = 0.01;
  emu::SceneModel scene(sc);
  emu::TiltDevice dev(scene);
  dev.latency_us = 3000;
  test::FakeLink link(dev, byte_faults(rate, seed));
  tufftilt::D801Config cfg;
  cfg.period_us = 20'000;
  cfg.timeout_us = 15'000;
  cfg.startup_gap_us = 5000;
  tufftilt::D801Driver<hal::fake::FakeSerialPort> drv(link.port, cfg);
  Outcome o;
  std::size_t next = 0;
  std::uint32_t delivered = 0;
  while (drv.counters().requests < requests || drv.busy()) {
    link.run(drv, 1000, 1000, [&](tufftilt::D801DriverEvent e) {
      if (e != tufftilt::D801DriverEvent::kReading) return;
      ++delivered;
      if (match_in_order(dev.sent_log, drv.reading(), next)) return;
      ++o.wrong;
      const auto& r = drv.reading();
      std::fprintf(stderr, "tilt, rate %g: wrong reading x %.3f y %.3f t %.3f serial %s\n", rate, r.x_deg,
                   r.y_deg, r.temp_c, r.serial.data());
    });
    if (link.clock.now_us() > 1000ull * 1'000'000) break;  // a unit that never starts up
  }
  finish(o, drv.counters(), delivered, link.faults.counters());
  return o;
}

Outcome sweep_st16(double rate, std::uint32_t requests, std::uint64_t seed) {
  emu::SceneConfig sc;
  sc.seed = seed;
  sc.n_stars = 12;
  emu::SceneModel scene(sc);
  emu::St16Device dev(scene);
  dev.latency_us = 2000;
  test::FakeLink link(dev, byte_faults(rate, seed));
  st16rt::St16Config cfg;
  cfg.period_us = 50'000;
  cfg.timeout_us = 20'000;
  st16rt::St16Driver<hal::fake::FakeSerialPort> drv(link.port, cfg);
  Outcome o;
  std::size_t next = 0;
  std::uint32_t delivered = 0;
  while (drv.counters().requests < requests || drv.busy()) {
    link.run(drv, 1000, 1000, [&](st16rt::St16Event e) {
      if (e != st16rt::St16Event::kResult) return;
      ++delivered;
      if (!match_in_order(dev.sent_log, drv.result(), next)) ++o.wrong;
    });
  }
  finish(o, drv.counters(), delivered, link.faults.counters());
  return o;
}

void print(const char* sensor, double rate, const Outcome& o) {
  std::printf(
      "{\"sensor\":\"%s\",\"byte_error_rate\":%g,\"requests\":%u,\"delivered\":%u,\"lost\":%u,"
      "\"wrong\":%u,\"retries\":%u,\"bytes_faulted\":%llu}\n",
      sensor, rate, o.requests, o.delivered, o.lost, o.wrong, o.retries,
      static_cast<unsigned long long>(o.bytes_faulted));
}

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t requests = 1000;
  std::uint64_t seed = 1;
  std::vector<double> rates;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--requests") == 0 && i + 1 < argc) {
      requests = static_cast<std::uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (std::strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      char* end = nullptr;
      const double r = std::strtod(argv[i], &end);
      if (end == argv[i] || *end != '\0' || !(r >= 0.0 && r <= 1.0)) {
        std::fprintf(stderr, "dss_noise_sweep: '%s' is not a rate in [0, 1]\n", argv[i]);
        return 2;
      }
      rates.push_back(r);
    }
  }
  if (rates.empty() || requests == 0) {
    std::fprintf(stderr, "usage: dss_noise_sweep [--requests N] [--seed S] RATE...\n");
    return 2;
  }
  for (const double r : rates) {
    print("tilt", r, sweep_tilt(r, requests, seed));
    print("st16", r, sweep_st16(r, requests, seed));
  }
  return 0;
}
