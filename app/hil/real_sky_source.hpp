#pragma once
// The emulated tracker's sky: the real sky (real_sky.hpp) at the scene's site, as the emulators'
// SkySource, so the ST-16RT emulator reports catalog ids and apparent directions the firmware
// can solve with.
#include <random>
#include <span>

#include "emulators/scene.hpp"
#include "hil/real_sky.hpp"

namespace dss::hil {

class RealSkySource final : public emu::SkySource {
 public:
  RealSkySource(const RealSkyConfig& cfg, double lat_rad, double lon_rad, double h_m)
      : cfg_(cfg), lat_rad_(lat_rad), lon_rad_(lon_rad), h_m_(h_m) {}

  std::size_t observe(std::int64_t t_utc_us, const Mat3& c_fs, std::span<emu::StarSighting> out,
                      std::mt19937_64& rng) override {
    const auto seen = observe_real_sky(cfg_, t_utc_us, lat_rad_, lon_rad_, h_m_, c_fs, rng);
    std::size_t n = 0;
    for (; n < seen.size() && n < out.size(); ++n) out[n] = {seen[n].id, seen[n].v_s, seen[n].mag};
    return n;
  }

 private:
  RealSkyConfig cfg_;
  double lat_rad_, lon_rad_, h_m_;
};

}  // namespace dss::hil
