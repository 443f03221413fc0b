#include "astro/refraction.hpp"

#include <cmath>

namespace dss::astro {

namespace {
// As SOFA atioq/atoiq: tan z is limited where the star is within ~3 deg of the horizon.
constexpr double kMinCosZenith = 0.05;
}  // namespace

void refraction_constants(const Atmosphere& atm, double& a_rad, double& b_rad) {
  // SOFA refco (Hohenkerk & Sinclair 1985; Stone 1996; Green 1987), with its parameter limits.
  const bool optic = atm.wavelength_um <= 100.0;
  const double t = std::fmin(std::fmax(atm.temp_c, -150.0), 200.0);
  const double p = std::fmin(std::fmax(atm.pressure_hpa, 0.0), 10000.0);
  const double r = std::fmin(std::fmax(atm.rh, 0.0), 1.0);
  const double w = std::fmin(std::fmax(atm.wavelength_um, 0.1), 1e6);
  double pw = 0.0;
  if (p > 0.0) {
    const double ps = std::pow(10.0, (0.7859 + 0.03477 * t) / (1.0 + 0.00412 * t)) *
                      (1.0 + p * (4.5e-6 + 6e-10 * t * t));
    pw = r * ps / (1.0 - (1.0 - r) * ps / p);
  }
  const double tk = t + 273.15;
  double gamma;
  if (optic) {
    const double wlsq = w * w;
    gamma = ((77.53484e-6 + (4.39108e-7 + 3.666e-9 / wlsq) / wlsq) * p - 11.2684e-6 * pw) / tk;
  } else {
    gamma = (77.6890e-6 * p - (6.3938e-6 - 0.375463 / tk) * pw) / tk;
  }
  double beta = 4.4474e-6 * tk;
  if (!optic) beta -= 0.0074 * pw * beta;
  a_rad = gamma * (1.0 - beta);
  b_rad = -gamma * (beta - gamma / 2.0);
}

void mars_refraction_constants(const Atmosphere& atm, double& a_rad, double& b_rad) {
  constexpr double kScaleHeightM = 11000.0, kMeanRadiusM = 3389500.0;
  a_rad = 441e-6 * (atm.pressure_hpa / 1013.25) * (273.15 / (atm.temp_c + 273.15));
  b_rad = -a_rad * (kScaleHeightM / kMeanRadiusM - 0.5 * a_rad);
}

double bennett_refraction_rad(double apparent_elevation_rad, const Atmosphere& atm) {
  if (!(atm.pressure_hpa > 0.0)) return 0.0;
  const double h_deg = std::fmax(apparent_elevation_rad * kDegPerRad, -1.0);
  const double r_arcmin = 1.0 / std::tan((h_deg + 7.31 / (h_deg + 4.4)) * kRadPerDeg);
  // Meeus' factor for other pressures and temperatures; the formula itself is for
  // 1010 hPa and 10 C. Bennett's curve is not exactly 0 at the zenith: subtract that.
  const double r0_arcmin = 1.0 / std::tan((90.0 + 7.31 / 94.4) * kRadPerDeg);
  const double scale = (atm.pressure_hpa / 1010.0) * (283.0 / (273.0 + atm.temp_c));
  return std::fmax(0.0, (r_arcmin - r0_arcmin) * scale) * (kRadPerDeg / 60.0);
}

Refraction::Refraction(const Atmosphere& atm) : atm_(atm) {
  active_ = atm.pressure_hpa > 0.0 && std::isfinite(atm.pressure_hpa);
  if (active_ && atm.model == RefractionModel::kRefco) refraction_constants(atm, a_rad_, b_rad_);
  if (active_ && atm.model == RefractionModel::kMarsCo2)
    mars_refraction_constants(atm, a_rad_, b_rad_);
}

double Refraction::from_observed_zenith_rad(double z_obs_rad) const {
  if (!active_) return 0.0;
  if (atm_.model == RefractionModel::kBennett) {
    return bennett_refraction_rad(0.5 * kPi - z_obs_rad, atm_);
  }
  const double tz = std::sin(z_obs_rad) / std::fmax(std::cos(z_obs_rad), kMinCosZenith);
  return (a_rad_ + b_rad_ * tz * tz) * tz;
}

double Refraction::from_true_zenith_rad(double z_true_rad) const {
  if (!active_) return 0.0;
  if (atm_.model == RefractionModel::kBennett) {
    double z_obs = z_true_rad;
    for (int k = 0; k < 8; ++k) z_obs = z_true_rad - from_observed_zenith_rad(z_obs);
    return z_true_rad - z_obs;
  }
  // SOFA atioq: A tan z + B tan^3 z evaluated at the true zenith distance, with one Newton
  // step for the difference between true and observed.
  const double z = std::fmax(std::cos(z_true_rad), kMinCosZenith);
  const double tz = std::sin(z_true_rad) / z;
  const double w = b_rad_ * tz * tz;
  return (a_rad_ + w) * tz / (1.0 + (a_rad_ + 3.0 * w) / (z * z));
}

namespace {
// Moves unit s within its vertical plane so that its zenith distance changes by dz.
Vec3 move_in_vertical(const Vec3& s, const Vec3& up, double dz) {
  const double c = s.dot(up);
  const Vec3 horiz = s - c * up;
  const double sz = horiz.norm();
  if (!(sz > 1e-12)) return s;  // at the zenith refraction does not move the star
  const double z = std::atan2(sz, c) + dz;
  return std::cos(z) * up + (std::sin(z) / sz) * horiz;
}
}  // namespace

Vec3 Refraction::remove(const Vec3& s_apparent, const Vec3& up) const {
  if (!active_) return s_apparent;
  const Vec3 u = up.normalized();
  const Vec3 s = s_apparent.normalized();
  const double z_obs = std::atan2(s.cross(u).norm(), s.dot(u));
  return move_in_vertical(s, u, from_observed_zenith_rad(z_obs));
}

Vec3 Refraction::add(const Vec3& s_airless, const Vec3& up) const {
  if (!active_) return s_airless;
  const Vec3 u = up.normalized();
  const Vec3 s = s_airless.normalized();
  const double z_true = std::atan2(s.cross(u).norm(), s.dot(u));
  return move_in_vertical(s, u, -from_true_zenith_rad(z_true));
}

Vec3 remove_refraction(const Vec3& s_apparent, const Vec3& up, const Atmosphere& atm) {
  return Refraction(atm).remove(s_apparent, up);
}

Vec3 add_refraction(const Vec3& s_airless, const Vec3& up, const Atmosphere& atm) {
  return Refraction(atm).add(s_airless, up);
}

}  // namespace dss::astro
