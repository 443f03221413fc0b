#include "tools/calibrate_site.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "astro/body.hpp"
#include "core/defaults.hpp"
#include "host/observation_log.hpp"
#include "tools/deflection_source.hpp"

namespace dss::tools {

namespace {

// The stamped time of the log's first frame: the lunar tide's time for a deflection model.
std::optional<astro::UtcTime> first_frame_utc(const std::string& log_text) {
  std::istringstream in(log_text);
  host::ObservationLogReader reader(in);
  host::LogLineResult line;
  while (reader.next(line)) {
    if (line.frame) return line.frame->utc;
  }
  return std::nullopt;
}

}  // namespace

bool SiteReduction::init(const host::Config& config, const std::string& log_text, std::string& error) {
  config_ = config;
  log_text_ = log_text;
  xi_rad_ = config.xi_arcsec * kRadPerArcsec;
  eta_rad_ = config.eta_arcsec * kRadPerArcsec;
  if (!config.deflection_from_model) return true;
  model_ = load_configured_deflection(config, error);
  if (!model_) return false;
  first_utc_ = first_frame_utc(log_text);
  if (!first_utc_) {
    error = "the log holds no frame";
    return false;
  }
  return true;
}

bool SiteReduction::campaign_at(const calib::CalSite& site, calib::Campaign& campaign,
                                calib::LogCampaignStats& stats, std::string& error) {
  host::Config cfg = config_;
  if (model_) {
    const gravity::DeflectionEstimate d = model_->at(site.lat_rad, site.lon_rad, site.h_m, first_utc_);
    xi_rad_ = d.xi_arcsec * kRadPerArcsec;
    eta_rad_ = d.eta_arcsec * kRadPerArcsec;
    sigma_north_m_ = d.sigma_north_m;
    sigma_east_m_ = d.sigma_east_m;
  }
  cfg.xi_arcsec = xi_rad_ / kRadPerArcsec;
  cfg.eta_arcsec = eta_rad_ / kRadPerArcsec;
  std::istringstream log(log_text_);
  stats = calib::LogCampaignStats{};
  calib::LogCampaignOptions options;
  options.body = cfg.body_id;  // docs/bodies.md: orientation, surface and air of the site's body
  return calib::campaign_from_log(log, cfg, site, options, campaign, stats, error);
}

SurfaceSite SiteReduction::surface_site(const calib::CalSite& astronomic) const {
  SurfaceSite out;
  out.site = astronomic;
  out.lat_normal_rad = astronomic.lat_rad - xi_rad_;
  out.site.lon_rad = wrap_pi(astronomic.lon_rad - eta_rad_ / std::cos(out.lat_normal_rad));
  const astro::Body& body = astro::body(config_.body_id);
  out.site.lat_rad = body.planetocentric_latitude
                         ? astro::planetocentric_from_planetographic_rad(body.surface, out.lat_normal_rad,
                                                                         astronomic.h_m)
                         : out.lat_normal_rad;
  return out;
}

bool SiteReduction::calibrate_free_site(double h_m, const calib::CalibrationParams& start,
                                        const calib::CalibrationOptions& options,
                                        calib::Campaign& campaign, calib::LogCampaignStats& stats,
                                        calib::CalibrationResult& result, std::string& error) {
  calib::CalSite site{defaults::kSiteLatDeg * kRadPerDeg, defaults::kSiteLonDeg * kRadPerDeg, h_m};
  if (!campaign_at(site, campaign, stats, error)) return false;
  calib::CalSite estimate;
  if (!calib::estimate_site(campaign, start, estimate)) {
    error = "no frame gives a fix with the configured calibration: no starting site";
    return false;
  }
  site = surface_site(estimate).site;
  std::fprintf(stderr, "dss calibrate: no site given: starting at %.6f, %.6f (median of the fixes)\n",
               site.lat_rad * kDegPerRad, site.lon_rad * kDegPerRad);
  for (int round = 0; round < 2; ++round) {
    if (!campaign_at(site, campaign, stats, error)) return false;
    if (!calib::calibrate(campaign, start, options, result, error)) return false;
    site = surface_site(result.site).site;
  }
  return true;
}

void SiteReduction::add_plumb_line_sigma(calib::CalibrationResult& result) const {
  if (!result.site_fitted) return;
  result.site_cov_ne_m2(0, 0) += sigma_north_m_ * sigma_north_m_;
  result.site_cov_ne_m2(1, 1) += sigma_east_m_ * sigma_east_m_;
}

void SiteReduction::write_site(const calib::CalibrationResult& result, nlohmann::ordered_json& out) const {
  const SurfaceSite s = surface_site(result.site);
  const astro::Body& body = astro::body(config_.body_id);
  nlohmann::ordered_json& j = out["site"];
  j["lat_deg"] = s.site.lat_rad * kDegPerRad;
  j["lon_deg"] = s.site.lon_rad * kDegPerRad;
  j["latitude"] = body.planetocentric_latitude ? "planetocentric" : "geodetic";
  if (body.planetocentric_latitude) j["lat_planetographic_deg"] = s.lat_normal_rad * kDegPerRad;
  j["body"] = body.name;
  j["deflection"] = {{"source", model_ ? "model" : "fixed"},
                     {"xi_arcsec", xi_rad_ / kRadPerArcsec},
                     {"eta_arcsec", eta_rad_ / kRadPerArcsec},
                     {"sigma_north_m", sigma_north_m_},
                     {"sigma_east_m", sigma_east_m_}};
}

}  // namespace dss::tools
