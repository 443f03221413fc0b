#include "tools/deflection_source.hpp"

#include <cmath>

#include "astro/body.hpp"
#include "core/geodesy.hpp"

namespace dss::tools {

std::shared_ptr<const gravity::DeflectionModel> load_configured_deflection(const host::Config& config,
                                                                           std::string& error) {
  astro::BodyId id = astro::BodyId::kEarth;
  if (!astro::body_from_name(config.body, id)) {
    error = "deflection: no gravity model for body '" + config.body + "'";
    return nullptr;
  }
  std::unique_ptr<gravity::DeflectionModel> m = gravity::load_deflection_model(id, gravity::default_gravity_paths(), 0, error);
  if (!m) error = "deflection: " + error;
  return m;
}

host::DeflectionAtSite deflection_at_site(std::shared_ptr<const gravity::DeflectionModel> model) {
  return [model](double lat_rad, double lon_rad, double h_m, const astro::UtcTime& t) {
    const gravity::DeflectionEstimate e = model->at(lat_rad, lon_rad, h_m, t);
    host::DeflectionAtFix d;
    d.xi_rad = e.xi_arcsec * kRadPerArcsec;
    d.eta_rad = e.eta_arcsec * kRadPerArcsec;
    d.sigma_north_m = e.sigma_north_m;
    d.sigma_east_m = e.sigma_east_m;
    return d;
  };
}

void astronomic_site(double lat_rad, double lon_rad, double xi_rad, double eta_rad, double& lat_astro_rad,
                     double& lon_astro_rad) {
  lat_astro_rad = lat_rad + xi_rad;
  lon_astro_rad = wrap_pi(lon_rad + eta_rad / std::cos(lat_rad));
}

}  // namespace dss::tools
