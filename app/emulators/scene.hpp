#pragma once
// The scene both emulated sensors look at: a site, a time, an attitude, sensor noise, the
// inclinometer's calibration errors and its temperature. The tracker's stars come through a
// small SkySource interface: SyntheticSky (random stars inside the field of view, from dss::sim)
// now; a real-sky source (catalog + apparent places) plugs in without touching the emulators.
// Host only.
#include <cstdint>
#include <memory>
#include <random>
#include <span>

#include "core/defaults.hpp"
#include "core/inclinometer_model.hpp"
#include "core/types.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::emu {

struct StarSighting {
  std::uint32_t id = 0;
  Vec3 v_s = Vec3::UnitZ();  // measured apparent unit vector in F_S (noise included)
  double mag = 0.0;
};

struct SceneConfig {
  double lat_deg = defaults::kSiteLatDeg;  // site (geodetic)
  double lon_deg = defaults::kSiteLonDeg;
  double heading_deg = 30.0;      // azimuth of the inclinometer x axis
  double beta_deg = 1.5;          // tilt of the inclinometer (C_AL = R1(gamma) R2(beta))
  double gamma_deg = -0.8;
  std::int64_t t0_utc_us = defaults::kEpochUtcUs;  // scene UTC at emulator start
  Mat3 c_sa = Mat3::Identity();
  int n_stars = 10;
  double sigma_star_arcsec = defaults::kSigmaStarArcsec;
  double sigma_incl_arcsec = defaults::kSigmaInclArcsec;
  InclinometerCalibration incl_errors{};  // the emulated unit's true (unknown to the host) errors
  double temp_c = 21.4;                   // inclinometer temperature
  double temp_drift_c_per_s = 0.0;
  std::uint64_t seed = defaults::kSeed;
};

// Where the tracker's stars come from.
class SkySource {
 public:
  virtual ~SkySource() = default;
  // Fills `out` with the stars seen at `t_utc_us` by a tracker of attitude c_fs (F_S -> F_F);
  // returns how many.
  virtual std::size_t observe(std::int64_t t_utc_us, const Mat3& c_fs, std::span<StarSighting> out,
                              std::mt19937_64& rng) = 0;
};

// Random stars inside the tracker's field (dss::sim), ids from the frame's draw, V 1..9.
class SyntheticSky final : public SkySource {
 public:
  explicit SyntheticSky(const SceneConfig& cfg) : cfg_(cfg) {}
  std::size_t observe(std::int64_t t_utc_us, const Mat3& c_fs, std::span<StarSighting> out,
                      std::mt19937_64& rng) override;

 private:
  SceneConfig cfg_;
};

struct TiltObservation {
  double x_deg = 0.0;  // raw reading theta~ as the unit reports it
  double y_deg = 0.0;
  double temp_c = 0.0;
};

class SceneModel {
 public:
  explicit SceneModel(const SceneConfig& cfg, std::unique_ptr<SkySource> sky = nullptr);

  // The tracker's result at `t_utc_us` (frame counter increments per call).
  st16rt::TrackerResult tracker_result(std::int64_t t_utc_us);
  // The inclinometer's raw reading at `t_utc_us`: the true gravity pushed backwards through the
  // unit's calibration errors (eq. 56, 7, 53, 6 inverted), plus noise.
  TiltObservation tilt_reading(std::int64_t t_utc_us);

  const SceneConfig& config() const { return cfg_; }
  Mat3 c_fs() const { return c_fs_; }
  Vec3 g_a_true() const { return g_a_; }

 private:
  SceneConfig cfg_;
  std::unique_ptr<SkySource> sky_;
  std::mt19937_64 rng_;
  Mat3 c_fs_;
  Vec3 g_a_;
  std::uint32_t frame_counter_ = 0;
};

// Raw angles (rad) that the calibration `cal` maps to g_a at temp_c: inverts the model by
// Newton steps (converges to < 1e-12 rad for tilts inside the sensor's range).
bool raw_angles_for_gravity(const Vec3& g_a, const InclinometerCalibration& cal, double temp_c,
                            double& x_rad, double& y_rad);

}  // namespace dss::emu
