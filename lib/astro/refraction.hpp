#pragma once
// Atmospheric refraction for star directions. Model: R = A tan z + B tan^3 z with A, B from
// pressure, temperature, relative humidity and wavelength exactly as SOFA/ERFA `refco`
// (default), or Bennett's formula (the paper's choice) scaled for pressure and temperature.
// Pressure 0 means no atmosphere. Vectors are in any frame; `up` = -g in that frame.
#include <cstdint>

#include "core/types.hpp"

namespace dss::astro {

enum class RefractionModel : std::uint8_t {
  kRefco,    // A tan z + B tan^3 z, A/B as SOFA refco
  kBennett,  // Bennett (1982) with the Meeus pressure/temperature factor
  kMarsCo2,  // A tan z + B tan^3 z for Mars's CO2 (docs/bodies.md); rh, wavelength ignored
};

struct Atmosphere {
  double pressure_hpa = 0.0;  // 0 = no atmosphere
  double temp_c = 10.0;
  double rh = 0.0;            // relative humidity 0..1
  double wavelength_um = 0.55;
  RefractionModel model = RefractionModel::kRefco;
};

// SOFA/ERFA refco: A, B in radians.
void refraction_constants(const Atmosphere& atm, double& a_rad, double& b_rad);

// The CO2 constants of Mars (docs/bodies.md): A = n - 1 = 441e-6 (P / 1013.25 hPa)
// (273.15 K / T), B = -A (H / r - A / 2) with H = 11 km, r = 3389.5 km.
void mars_refraction_constants(const Atmosphere& atm, double& a_rad, double& b_rad);

// Bennett's refraction R (rad) for an apparent (observed) elevation.
double bennett_refraction_rad(double apparent_elevation_rad, const Atmosphere& atm);

// Precomputed model: the per-star calls are then a few flops.
class Refraction {
 public:
  explicit Refraction(const Atmosphere& atm);
  bool active() const { return active_; }
  // Refraction (rad, >= 0) to subtract from the observed zenith distance z_obs.
  double from_observed_zenith_rad(double z_obs_rad) const;
  // Refraction (rad) to subtract from the airless zenith distance z_true to get the observed.
  double from_true_zenith_rad(double z_true_rad) const;
  Vec3 remove(const Vec3& s_apparent, const Vec3& up) const;
  Vec3 add(const Vec3& s_airless, const Vec3& up) const;

 private:
  Atmosphere atm_;
  bool active_ = false;
  double a_rad_ = 0.0, b_rad_ = 0.0;
};

// Airless unit vector from a measured apparent one: the star moves away from `up` by R.
Vec3 remove_refraction(const Vec3& s_apparent, const Vec3& up, const Atmosphere& atm);
// Apparent unit vector from an airless one (for simulators): the inverse of remove_refraction.
Vec3 add_refraction(const Vec3& s_airless, const Vec3& up, const Atmosphere& atm);

}  // namespace dss::astro
