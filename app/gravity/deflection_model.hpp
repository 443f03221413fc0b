#pragma once
// The deflection of the vertical of a body at a site (docs/gravity.md), with its uncertainty:
// - Earth: the EGM96 geoid on a 15' grid (Debian's proj-data), xi and eta from its slope;
// - Mars: JGMRO_120F, Moon: JGL165P1 (data/gravity), summed by GeographicLib, plus the
//   centrifugal term of the body's rotation; on the Moon also the Earth's tide at the given time.
// Latitudes are the body's own (docs/bodies.md): geodetic on Earth, the observer's
// planetocentric latitude on Mars, planetocentric on the lunar sphere. xi, eta map astronomic to
// planetographic (docs/conventions.md): phi = Phi - xi, lambda = Lambda - eta / cos phi.
#include <memory>
#include <optional>
#include <string>

#include "astro/body.hpp"
#include "astro/time_scales.hpp"
#include "gravity/field_deflection.hpp"

namespace dss::gravity {

struct DeflectionEstimate {
  double xi_arcsec = 0.0, eta_arcsec = 0.0;  // north, east (field + centrifugal + tide)
  double undulation_m = 0.0;                 // geoid / areoid / selenoid height above the surface
  double commission_arcsec = 0.0;            // per component: the coefficients' sigmas
  double omission_arcsec = 0.0;              // per component: beyond the model's degree
  double tide_unmodelled_arcsec = 0.0;       // per component: the lunar tide when no time is given
  double sigma_arcsec = 0.0;                 // per component: the three above in quadrature
  double sigma_north_m = 0.0, sigma_east_m = 0.0;  // sigma_arcsec on the ground
  bool tide_modelled = false;
  double tide_xi_arcsec = 0.0, tide_eta_arcsec = 0.0;  // the tide's part of xi, eta
  double lat_planetographic_rad = 0.0;                 // the site's surface-normal latitude
};

struct GravityPaths {
  std::string fields_dir;  // the unpacked data/gravity (the build's copy by default)
  std::string geoid_grid;  // EGM96 .gtx (proj-data's by default)
};
GravityPaths default_gravity_paths();  // DSS_GRAVITY_DIR / DSS_GEOID_GRID from the environment, else the build's

class DeflectionModel {
 public:
  virtual ~DeflectionModel() = default;
  // lat in the body's convention, h above its reference surface; utc: the lunar tide's time.
  virtual DeflectionEstimate at(double lat_rad, double lon_rad, double h_m,
                                const std::optional<astro::UtcTime>& utc) const = 0;
  virtual std::string description() const = 0;
  // The spherical-harmonic field (Mars, Moon); nullptr on Earth.
  virtual const FieldDeflection* field() const { return nullptr; }
  const astro::Body& body() const { return *body_; }

 protected:
  explicit DeflectionModel(const astro::Body& b) : body_(&b) {}

 private:
  const astro::Body* body_;
};

// max_degree truncates a harmonic field (0: the model's own). nullptr with `error` when a file
// is missing or malformed.
std::unique_ptr<DeflectionModel> load_deflection_model(astro::BodyId body, const GravityPaths& paths,
                                                       int max_degree, std::string& error);

}  // namespace dss::gravity
