#include "hil/real_sky.hpp"

#include <algorithm>
#include <cmath>

#include "astro/apparent_place.hpp"
#include "catalog/catalog.hpp"
#include "core/frames.hpp"

namespace dss::hil {

std::vector<SeenStar> observe_real_sky(const RealSkyConfig& cfg, std::int64_t t_utc_us,
                                       double lat_rad, double lon_rad, double h_m, const Mat3& c_fs,
                                       std::mt19937_64& rng) {
  std::vector<SeenStar> out;
  astro::ApparentPlace ap;
  astro::ApparentPlaceOptions options;
  options.body = cfg.body;
  if (ap.prepare(astro::UtcTime{t_utc_us, false}, cfg.eop, lat_rad, lon_rad, h_m, options) != Status::kOk) return out;
  astro::Atmosphere air = cfg.atmosphere;
  if (astro::body(cfg.body).atmosphere == astro::AtmosphereKind::kCarbonDioxide)
    air.model = astro::RefractionModel::kMarsCo2;
  const Vec3 boresight_f = c_fs.col(2);
  const Vec3 boresight_i = ap.c_fi().transpose() * boresight_f;
  // Quick cut on the J2000 direction (a generous cone around the field's diagonal).
  const double cone = std::cos(std::hypot(cfg.half_fov_x_rad, cfg.half_fov_y_rad) + 1.0 * kRadPerDeg);
  const double tx = std::tan(cfg.half_fov_x_rad), ty = std::tan(cfg.half_fov_y_rad);
  const Vec3 up_f = -gravity_f_from_lat_lon(lat_rad, lon_rad);
  std::vector<std::pair<double, SeenStar>> found;
  const std::size_t n = catalog::size();
  for (std::size_t i = 0; i < n; ++i) {
    catalog::CatalogEntry e;
    if (!catalog::entry_at(i, e) || static_cast<double>(e.v_mag) > cfg.mag_limit) continue;
    const Vec3 u(std::cos(e.dec_rad) * std::cos(e.ra_rad), std::cos(e.dec_rad) * std::sin(e.ra_rad),
                 std::sin(e.dec_rad));
    if (u.dot(boresight_i) < cone) continue;
    astro::StarPlace place{e.ra_rad, e.dec_rad, e.pmra_rad_per_yr, e.pmdec_rad_per_yr, e.parallax_rad};
    Vec3 s_f = ap.star_f(place);
    if (air.pressure_hpa > 0.0) s_f = astro::add_refraction(s_f, up_f, air);
    const Vec3 s_s = c_fs.transpose() * s_f;
    if (s_s.z() <= 0.0 || std::fabs(s_s.x() / s_s.z()) > tx || std::fabs(s_s.y() / s_s.z()) > ty) continue;
    SeenStar s;
    s.id = e.id;
    s.v_s_true = s_s.normalized();
    s.mag = static_cast<double>(e.v_mag);
    found.emplace_back(s.mag, s);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& [mag, s] : found) {
    if (static_cast<int>(out.size()) >= cfg.max_stars) break;
    // Two axes perpendicular to the star, sigma each.
    const Vec3 a = s.v_s_true.unitOrthogonal();
    const Vec3 b = s.v_s_true.cross(a);
    s.v_s = (s.v_s_true + cfg.sigma_star_rad * (n01(rng) * a + n01(rng) * b)).normalized();
    out.push_back(s);
  }
  return out;
}

std::uint32_t nearest_other_star(std::uint32_t id, double mag_limit, double max_sep_rad) {
  catalog::CatalogEntry self;
  if (!catalog::find_by_id(id, self)) return 0;
  const auto dir = [](const catalog::CatalogEntry& e) {
    return Vec3(std::cos(e.dec_rad) * std::cos(e.ra_rad), std::cos(e.dec_rad) * std::sin(e.ra_rad),
                std::sin(e.dec_rad));
  };
  const Vec3 u = dir(self);
  double best_cos = std::cos(max_sep_rad);
  std::uint32_t best = 0;
  const std::size_t n = catalog::size();
  for (std::size_t i = 0; i < n; ++i) {
    catalog::CatalogEntry e;
    if (!catalog::entry_at(i, e) || e.id == id || static_cast<double>(e.v_mag) > mag_limit) continue;
    const double c = dir(e).dot(u);
    if (c > best_cos) {
      best_cos = c;
      best = e.id;
    }
  }
  return best;
}

}  // namespace dss::hil
