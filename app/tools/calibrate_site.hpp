#pragma once
// The site side of `dss calibrate` (docs/calibration.md): the observation log reduced at a site
// on the configured body under its plumb line, and the free-site fit's rounds of reduction and
// fit. The plumb line is the configuration's fixed xi, eta, or with "deflection": {"source":
// "model"} the body's gravity model at the site (docs/gravity.md), whose uncertainty then
// widens the fitted site's covariance.
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "calib/calibrate.hpp"
#include "calib/campaign_from_log.hpp"
#include "gravity/deflection_model.hpp"
#include "host/config.hpp"

namespace dss::tools {

// A site in the tools' convention (docs/bodies.md): latitude geodetic on the Earth,
// planetocentric on Mars and the Moon, as `--site` takes it.
struct SurfaceSite {
  calib::CalSite site;
  double lat_normal_rad = 0.0;  // geodetic / planetographic (the ellipsoid normal)
};

class SiteReduction {
 public:
  // `config.body_id` is the site's body. False with `error` when the deflection model cannot be
  // loaded or the log holds no frame to time it.
  bool init(const host::Config& config, const std::string& log_text, std::string& error);

  // The campaign of the log at `site` (tools' convention): the apparent places and refraction
  // reduced there, the site taken to its astronomic vertical.
  bool campaign_at(const calib::CalSite& site, calib::Campaign& campaign, calib::LogCampaignStats& stats,
                   std::string& error);

  // Without a known site: the log reduced at a provisional site, a starting site from the median
  // of the per-frame fixes, then twice the reduction there and the fit (so the reduction's
  // site-dependent terms, plumb line, refraction and diurnal aberration, are the fit's).
  bool calibrate_free_site(double h_m, const calib::CalibrationParams& start,
                           const calib::CalibrationOptions& options, calib::Campaign& campaign,
                           calib::LogCampaignStats& stats, calib::CalibrationResult& result,
                           std::string& error);

  // The fitted astronomic site in the tools' convention (the last reduction's plumb line off).
  SurfaceSite surface_site(const calib::CalSite& astronomic) const;

  // The plumb line's own uncertainty (a deflection model's sigma; 0 for a fixed deflection)
  // added to the fitted site's north-east covariance: it moves the site one for one.
  void add_plumb_line_sigma(calib::CalibrationResult& result) const;

  // result_to_json's "site" completed: lat_deg, lon_deg in the body's convention, "latitude"
  // naming it, "body" and the plumb line used ("deflection").
  void write_site(const calib::CalibrationResult& result, nlohmann::ordered_json& out) const;

 private:
  host::Config config_;
  std::string log_text_;
  std::shared_ptr<const gravity::DeflectionModel> model_;
  std::optional<astro::UtcTime> first_utc_;
  double xi_rad_ = 0.0, eta_rad_ = 0.0;               // the last reduction's plumb line
  double sigma_north_m_ = 0.0, sigma_east_m_ = 0.0;   // its model sigma (0 when fixed)
};

}  // namespace dss::tools
