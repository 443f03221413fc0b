#pragma once
// "deflection": {"source": "model"} (docs/gravity.md) for the commands that solve or simulate:
// the body's gravity model, loaded once, as the solve's per-fix deflection and as the
// simulator's astronomic vertical.
#include <memory>
#include <string>

#include "gravity/deflection_model.hpp"
#include "host/config.hpp"
#include "host/solve_pipeline.hpp"

namespace dss::tools {

// The configured body's model; nullptr with `error` when it cannot be loaded.
std::shared_ptr<const gravity::DeflectionModel> load_configured_deflection(const host::Config& config,
                                                                           std::string& error);

// The solve's per-fix deflection from a model.
host::DeflectionAtSite deflection_at_site(std::shared_ptr<const gravity::DeflectionModel> model);

// The astronomic latitude and longitude of the plumb line at a site (planetographic lat, as the
// configured deflection maps it: Phi = phi + xi, Lambda = lambda + eta / cos phi).
void astronomic_site(double lat_rad, double lon_rad, double xi_rad, double eta_rad, double& lat_astro_rad,
                     double& lon_astro_rad);

}  // namespace dss::tools
