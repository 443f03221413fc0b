#include "synthetic_log.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>

#include "astro/apparent_place.hpp"

namespace dss::calib::synth {

namespace {

std::string iso8601(std::int64_t t_us) {
  const std::time_t s = static_cast<std::time_t>(t_us / 1000000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(t_us % 1000000));
  return buf;
}

// The ICRS place whose apparent direction in F_F is s_f (fixed-point on the small aberration).
astro::StarPlace place_for(const astro::ApparentPlace& ap, const Vec3& s_f) {
  Vec3 u = ap.c_fi().transpose() * s_f;
  astro::StarPlace p;
  for (int it = 0; it < 6; ++it) {
    p.ra_rad = std::atan2(u.y(), u.x());
    if (p.ra_rad < 0) p.ra_rad += kTwoPi;
    p.dec_rad = std::asin(std::fmax(-1.0, std::fmin(1.0, u.z())));
    const Vec3 got = ap.star_f(p);
    u = (u + ap.c_fi().transpose() * (s_f - got)).normalized();
  }
  return p;
}

}  // namespace

bool write_log_campaign(CampaignSpec spec, std::int64_t t0_utc_us, std::mt19937_64& rng,
                        std::ostream& log, std::ostream& config) {
  astro::ApparentPlace ap;
  const double lat = spec.lat_deg * kRadPerDeg, lon = spec.lon_deg * kRadPerDeg;
  if (ap.prepare(t0_utc_us, astro::EarthOrientationParams{}, lat, lon, 0.0) != Status::kOk) return false;
  spec.cip_f = ap.cip_axis_f();
  const Campaign c = make_campaign(spec, rng);
  char buf[160];
  for (const CalFrame& f : c.frames) {
    const std::int64_t t_us = t0_utc_us + static_cast<std::int64_t>(std::llround(f.t_s * 1e6));
    if (ap.prepare(t_us, astro::EarthOrientationParams{}, lat, lon, 0.0) != Status::kOk) return false;
    log << "{\"t\": \"" << iso8601(t_us) << "\", \"stars\": [";
    for (std::size_t i = 0; i < f.stars.size(); ++i) {
      const astro::StarPlace p = place_for(ap, f.stars[i].s_f);
      const Vec3& v = f.stars[i].s_s;
      std::snprintf(buf, sizeof buf, "%s{\"id\": %zu, \"v\": [%.17g, %.17g, %.17g], \"ra\": %.12f, \"dec\": %.12f}",
                    i ? ", " : "", i + 1, v.x(), v.y(), v.z(), p.ra_rad * kDegPerRad, p.dec_rad * kDegPerRad);
      log << buf;
    }
    std::snprintf(buf, sizeof buf, "], \"incl\": {\"x_deg\": %.15g, \"y_deg\": %.15g, \"temp_c\": %.6f}, \"orientation\": %d}\n",
                  f.incl.x_rad * kDegPerRad, f.incl.y_rad * kDegPerRad, f.incl.temp_c, f.orientation);
    log << buf;
  }
  std::snprintf(buf, sizeof buf, "{\"noise\": {\"sigma_star_arcsec\": %g, \"sigma_incl_arcsec\": %g}}\n",
                spec.sigma_star_arcsec, spec.sigma_incl_arcsec);
  config << buf;
  return static_cast<bool>(log) && static_cast<bool>(config);
}

}  // namespace dss::calib::synth
