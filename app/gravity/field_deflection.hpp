#pragma once
// The deflection of the vertical and the geoid (areoid, selenoid) height of a spherical-harmonic
// field over a body's reference surface (docs/gravity.md). The field may live in a frame of its
// own (the Moon's principal axes): c_model_f maps body-fixed (IAU) vectors into it.
// The geoid height is relative to the equipotential W0 = the mean gravity potential over the
// reference surface (so it averages zero there), by Bruns' formula with one Newton step.
#include <memory>
#include <vector>

#include "core/geodesy.hpp"
#include "gravity/harmonic_gravity.hpp"
#include "gravity/vertical_deflection.hpp"

namespace dss::gravity {

// One latitude row of a grid in the model frame: deflection and geoid height at `lons_rad`.
struct GridRow {
  std::vector<VerticalDeflection> deflection;
  std::vector<double> undulation_m;
};

class FieldDeflection {
 public:
  FieldDeflection(std::shared_ptr<const ShaModel> model, int max_degree, double omega_rad_per_s,
                  const Ellipsoid& surface, const Mat3& c_model_f);

  // At planetographic lat, lon, h above the surface; extra_f: an acceleration added to gravity
  // (body-fixed, e.g. a tide).
  VerticalDeflection at(double lat_graphic_rad, double lon_rad, double h_m,
                        const Vec3& extra_f = Vec3::Zero()) const;
  double undulation_m(double lat_graphic_rad, double lon_rad) const;
  // Gravity (m/s^2) in the body-fixed frame at the body-fixed position r_f.
  Vec3 gravity_f(const Vec3& r_f) const;

  // A latitude row on the reference surface (h = 0), in the model frame (for maps and global
  // statistics: no frame rotation, about N times faster per point than `at`).
  GridRow row(double lat_graphic_rad, const std::vector<double>& lons_rad) const;

  const HarmonicGravity& harmonic() const { return harmonic_; }
  double reference_potential() const { return w0_; }

 private:
  double mean_surface_potential() const;
  HarmonicGravity harmonic_;
  Ellipsoid surface_;
  Mat3 c_model_f_;
  double w0_ = 0.0;
};

}  // namespace dss::gravity
