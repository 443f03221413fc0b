#pragma once
// The emulated tracker's sky: the real sky (real_sky.hpp) at the scene's site, as the emulators'
// SkySource, so the ST-16RT emulator reports catalog ids and apparent directions the firmware
// can solve with; optionally misidentifying stars: at a rate per star, a star's id is replaced by
// that of its nearest catalog neighbour (the direction stays the measured one), the commonest
// star-tracker fault (docs/integrity.md).
#include <random>
#include <span>

#include "emulators/scene.hpp"
#include "hil/real_sky.hpp"

namespace dss::hil {

class RealSkySource final : public emu::SkySource {
 public:
  RealSkySource(const RealSkyConfig& cfg, double lat_rad, double lon_rad, double h_m,
                double misidentify_rate = 0.0)
      : cfg_(cfg), lat_rad_(lat_rad), lon_rad_(lon_rad), h_m_(h_m), misidentify_rate_(misidentify_rate) {}

  std::size_t observe(std::int64_t t_utc_us, const Mat3& c_fs, std::span<emu::StarSighting> out,
                      std::mt19937_64& rng) override {
    const auto seen = observe_real_sky(cfg_, t_utc_us, lat_rad_, lon_rad_, h_m_, c_fs, rng);
    std::size_t n = 0;
    for (; n < seen.size() && n < out.size(); ++n) out[n] = {seen[n].id, seen[n].v_s, seen[n].mag};
    if (misidentify_rate_ > 0.0) {
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      for (std::size_t i = 0; i < n; ++i) {
        if (u01(rng) >= misidentify_rate_) continue;
        const std::uint32_t other = nearest_other_star(out[i].id, cfg_.mag_limit, kMaxNeighbourRad);
        if (other == 0) continue;
        out[i].id = other;
        ++misidentified_;
      }
    }
    return n;
  }

  // Stars whose id was replaced so far.
  std::uint64_t misidentified() const { return misidentified_; }

 private:
  RealSkyConfig cfg_;
  double lat_rad_, lon_rad_, h_m_;
  double misidentify_rate_;
  std::uint64_t misidentified_ = 0;
};

}  // namespace dss::hil
