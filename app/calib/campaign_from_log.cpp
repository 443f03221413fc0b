#include "calib/campaign_from_log.hpp"

#include <cmath>
#include <optional>

#include "astro/apparent_place.hpp"
#include "astro/refraction.hpp"
#include "catalog/catalog.hpp"
#include "core/frames.hpp"
#include "host/observation_log.hpp"

namespace dss::calib {

namespace {

constexpr std::size_t kMaxErrorsKept = 10;

void note(LogCampaignStats& s, const std::string& e) {
  if (s.errors.size() < kMaxErrorsKept) s.errors.push_back(e);
}

std::optional<astro::StarPlace> place_of(const host::StarRecord& r) {
  if (r.ra_deg && r.dec_deg) {
    return astro::star_place_from_catalog_units(*r.ra_deg, *r.dec_deg, r.pmra_mas_per_yr.value_or(0.0),
                                                r.pmdec_mas_per_yr.value_or(0.0),
                                                r.plx_mas.value_or(0.0));
  }
  if (!r.id) return std::nullopt;
  catalog::CatalogEntry e;
  if (!catalog::find_by_id(*r.id, e)) return std::nullopt;
  astro::StarPlace p;
  p.ra_rad = e.ra_rad;
  p.dec_rad = e.dec_rad;
  p.pmra_rad_per_yr = e.pmra_rad_per_yr;
  p.pmdec_rad_per_yr = e.pmdec_rad_per_yr;
  p.parallax_rad = e.parallax_rad;
  return p;
}

}  // namespace

bool campaign_from_log(std::istream& log, const host::Config& cfg, const CalSite& site,
                       const LogCampaignOptions& opt, Campaign& out, LogCampaignStats& stats,
                       std::string& error) {
  Campaign c;
  const astro::Body& body = astro::body(opt.body);
  if (body.atmosphere == astro::AtmosphereKind::kNone && cfg.atmosphere.pressure_hpa != 0.0) {
    error = std::string("the ") + body.name + " has no atmosphere: the configuration's pressure must be 0";
    return false;
  }
  const double normal_lat_rad = body.planetocentric_latitude
                                    ? astro::planetographic_from_planetocentric_rad(body.surface, site.lat_rad, site.h_m)
                                    : site.lat_rad;
  const double xi = cfg.xi_arcsec * kRadPerArcsec, eta = cfg.eta_arcsec * kRadPerArcsec;
  c.site.lat_rad = normal_lat_rad + xi;
  c.site.lon_rad = site.lon_rad + eta / std::cos(normal_lat_rad);
  c.site.h_m = site.h_m;
  c.setup.c_sa = cfg.c_sa;
  c.setup.noise = cfg.noise;
  c.setup.ellipsoid = body.surface;
  c.setup.rotation_rate_rad_per_s = body.rotation_rate_rad_per_s;
  astro::Atmosphere air = cfg.atmosphere;
  if (body.atmosphere == astro::AtmosphereKind::kCarbonDioxide) air.model = astro::RefractionModel::kMarsCo2;
  const astro::Refraction refraction(air);
  const Vec3 up_f = -gravity_f_from_lat_lon(c.site.lat_rad, c.site.lon_rad);

  host::ObservationLogReader reader(log);
  host::LogLineResult line;
  astro::ApparentPlace epoch;  // the last full reduction
  std::optional<astro::UtcTime> epoch_utc, first_utc;
  while (reader.next(line)) {
    ++stats.lines;
    if (!line.frame) {
      ++stats.malformed_lines;
      note(stats, line.error);
      continue;
    }
    const host::ObservationFrame& f = *line.frame;
    if (!f.incl) {
      ++stats.frames_without_inclinometer;
      continue;
    }
    double since_epoch_s = 0.0;
    if (!epoch_utc || astro::utc_elapsed_s(*epoch_utc, f.utc, since_epoch_s) != Status::kOk ||
        std::fabs(since_epoch_s) > opt.fast_path_max_s) {
      astro::ApparentPlaceOptions place_options;
      place_options.body = opt.body;
      if (epoch.prepare(f.utc, cfg.eop, c.site.lat_rad, c.site.lon_rad, c.site.h_m, place_options) !=
          Status::kOk) {
        ++stats.frames_unusable;
        note(stats, "line " + std::to_string(f.line) + ": the astronomy failed for t " + f.t);
        continue;
      }
      epoch_utc = f.utc;
      since_epoch_s = 0.0;
    }
    astro::ApparentPlace here = epoch;
    if (since_epoch_s != 0.0) here.advance(since_epoch_s);
    if (!first_utc) first_utc = f.utc;

    CalFrame frame;
    frame.cip_f = here.cip_axis_f();
    frame.orientation = f.orientation.value_or(0);
    astro::utc_elapsed_s(*first_utc, f.utc, frame.t_s);
    frame.incl.x_rad = f.incl->x_deg * kRadPerDeg;
    frame.incl.y_rad = f.incl->y_deg * kRadPerDeg;
    frame.incl.temp_c = f.incl->temp_c.value_or(cfg.incl.t_cal_c);
    const bool without_temp = !f.incl->temp_c;
    for (const host::StarRecord& s : f.stars) {
      const std::optional<astro::StarPlace> place = place_of(s);
      if (!place) {
        ++stats.stars_unidentified;
        continue;
      }
      CalStar cs;
      cs.s_s = s.v_s;
      // Apparent (refracted) direction at the known site, as the tracker sees it.
      cs.s_f = refraction.active() ? refraction.add(here.star_f(*place), up_f) : here.star_f(*place);
      cs.id = s.id ? static_cast<std::int64_t>(*s.id) : -1;
      frame.stars.push_back(cs);
    }
    if (frame.stars.empty()) {
      ++stats.frames_unusable;
      continue;
    }
    stats.stars_used += static_cast<int>(frame.stars.size());
    ++stats.frames_used;
    if (without_temp && ++stats.frames_without_temp <= 5) stats.lines_without_temp.push_back(f.line);
    c.frames.push_back(std::move(frame));
  }
  if (c.frames.empty()) {
    error = "the log holds no usable frame (" + std::to_string(stats.lines) + " lines, " +
            std::to_string(stats.malformed_lines) + " malformed, " +
            std::to_string(stats.frames_without_inclinometer) + " without inclinometer)";
    if (!stats.errors.empty()) error += "; first error: " + stats.errors.front();
    return false;
  }
  out = std::move(c);
  return true;
}

}  // namespace dss::calib
