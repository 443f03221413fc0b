#pragma once
// Gravity of a spherical-harmonic field in the body-fixed frame: the gradient of the potential
// GM/a * sum (a/r)^(n+1) (C_nm cos m lambda + S_nm sin m lambda) P_nm, summed by GeographicLib's
// SphericalHarmonic (Clenshaw, fully normalized), plus the centrifugal term of the body's
// rotation about its z axis. Optionally truncated to a smaller degree.
#include <GeographicLib/CircularEngine.hpp>
#include <GeographicLib/SphericalHarmonic.hpp>
#include <memory>

#include "core/types.hpp"
#include "gravity/sha_model.hpp"

namespace dss::gravity {

class HarmonicGravity {
 public:
  // max_degree <= model degree (a smaller one truncates the sum); omega: rotation rate.
  HarmonicGravity(std::shared_ptr<const ShaModel> model, int max_degree, double omega_rad_per_s);

  // Gravity (gravitation + centrifugal), m/s^2, at the body-fixed position r.
  Vec3 acceleration(const Vec3& r_m) const;
  // The gravity potential W = V + omega^2 (x^2 + y^2) / 2, m^2/s^2.
  double potential(const Vec3& r_m) const;

  // The same along one circle of latitude (radius p_m from the axis, height z_m above the
  // equator plane): about N times faster per point, for grids.
  class Circle {
   public:
    // Gravity (m/s^2) at the longitude; returns the potential W there (m^2/s^2).
    double evaluate(double lon_rad, Vec3& acceleration) const;
   private:
    friend class HarmonicGravity;
    GeographicLib::CircularEngine engine_;
    double scale_ = 0.0, p_m_ = 0.0, omega2_ = 0.0;
  };
  Circle circle(double p_m, double z_m) const;

  int degree() const { return degree_; }
  const ShaModel& model() const { return *model_; }

 private:
  std::shared_ptr<const ShaModel> model_;
  int degree_;
  double omega_;
  GeographicLib::SphericalHarmonic harmonic_;
};

}  // namespace dss::gravity
