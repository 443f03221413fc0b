#include "astro/apparent_place.hpp"

#include <cmath>

#include "core/geodesy.hpp"

namespace dss::astro {

namespace {
constexpr double kLightTimeAuS = kAuM / kSpeedOfLightMPerS;  // 499.004784 s
constexpr double kLightTimeAuYears = kLightTimeAuS / kSecondsPerDay / kDaysPerJulianYear;
constexpr double kMasToRad = kRadPerArcsec * 1e-3;

bool observer_in_range(double lat_rad, double lon_rad, double h_m) {
  return std::isfinite(lat_rad) && std::isfinite(lon_rad) && std::isfinite(h_m) &&
         std::fabs(lat_rad) <= 0.5 * kPi + 1e-9 && std::fabs(h_m) <= 1e5;
}
}  // namespace

StarPlace star_place_from_catalog_units(double ra_deg, double dec_deg, double pmra_mas_per_yr,
                                        double pmdec_mas_per_yr, double parallax_mas) {
  return StarPlace{ra_deg * kRadPerDeg, dec_deg * kRadPerDeg, pmra_mas_per_yr * kMasToRad,
                   pmdec_mas_per_yr * kMasToRad, parallax_mas * kMasToRad};
}

Status ApparentPlace::prepare(std::int64_t t_utc_us, const EarthOrientationParams& eop,
                              double approx_lat_rad, double approx_lon_rad, double h_m) {
  return prepare(UtcTime{t_utc_us, false}, eop, approx_lat_rad, approx_lon_rad, h_m,
                 ApparentPlaceOptions{});
}

Status ApparentPlace::prepare(const UtcTime& utc, const EarthOrientationParams& eop,
                              double approx_lat_rad, double approx_lon_rad, double h_m,
                              const ApparentPlaceOptions& options) {
  // Checked before any state changes, so a refused call leaves the previous epoch in place.
  if (!observer_in_range(approx_lat_rad, approx_lon_rad, h_m)) return Status::kInvalidInput;
  const LeapSecondTable& table =
      options.leap_seconds != nullptr ? *options.leap_seconds : LeapSecondTable::builtin();
  const Body& b = astro::body(options.body);
  const Status st = b.pole != nullptr ? prepare_iau_body(b, utc, table)
                                      : prepare_earth(utc, eop, options, table);
  if (st != Status::kOk) return st;
  diurnal_ = options.diurnal_aberration;
  return set_observer(approx_lat_rad, approx_lon_rad, h_m);
}

// The Earth: IAU 2006/2000 orientation with the EOP, UT1 from dut1.
Status ApparentPlace::prepare_earth(const UtcTime& utc, const EarthOrientationParams& eop,
                                    const ApparentPlaceOptions& options,
                                    const LeapSecondTable& table) {
  JulianDate tt, ut1;
  Status st = utc_to_tt(utc, tt, table);
  if (st != Status::kOk) return st;
  st = utc_to_ut1(utc, eop.dut1_s, ut1, table);
  if (st != Status::kOk) return st;
  EarthOrientation eo;
  st = eo.compute(tt, ut1, eop, options.nutation);
  if (st != Status::kOk) return st;
  body_ = &kEarthBody;
  eo_ = eo;
  tt_ = tt;
  ut1_ = ut1;
  earth_ = earth_state(tt);  // TDB - TT (< 2 ms) moves the Earth by < 6 cm
  pm_years_ = tt.days_since_j2000() / kDaysPerJulianYear;
  return Status::kOk;
}

// An IAU body: C_FI from its pole and prime meridian at TDB (no light time: the observer
// stands on the body), its centre at TDB; UT1 is not used.
Status ApparentPlace::prepare_iau_body(const Body& b, const UtcTime& utc,
                                       const LeapSecondTable& table) {
  JulianDate tt;
  const Status st = utc_to_tt(utc, tt, table);
  if (st != Status::kOk) return st;
  const JulianDate tdb = tt.plus_seconds(tdb_minus_tt_s(tt));
  const PoleAngles pole = b.pole(tdb);
  if (!std::isfinite(pole.ra_rad) || !std::isfinite(pole.dec_rad) || !std::isfinite(pole.w_rad))
    return Status::kInvalidInput;
  body_ = &b;
  eo_.set_iau_rotation(pole_node_matrix(pole), pole.w_rad, b.rotation_rate_rad_per_s);
  tt_ = tt;
  ut1_ = tt;
  earth_ = b.state(tdb);
  pm_years_ = tdb.days_since_j2000() / kDaysPerJulianYear;
  return Status::kOk;
}

Status ApparentPlace::set_observer(double lat_rad, double lon_rad, double h_m) {
  if (!observer_in_range(lat_rad, lon_rad, h_m)) return Status::kInvalidInput;
  lat_rad_ = lat_rad;
  lon_rad_ = lon_rad;
  h_m_ = h_m;
  update_observer_terms();
  return Status::kOk;
}

void ApparentPlace::advance(double dt_s) {
  eo_.advance(dt_s);
  update_observer_terms();
}

void ApparentPlace::update_observer_terms() {
  // Observer in TIRS -> CIRS, its rotation velocity omega x r there, both to GCRS.
  const Vec3 r_f = position_f_from_geodetic(body_->surface, lat_rad_, lon_rad_, h_m_);
  const Vec3 r_t = eo_.polar_motion().transpose() * r_f;
  const double c = std::cos(eo_.era_rad()), s = std::sin(eo_.era_rad());
  const Vec3 r_c(c * r_t.x() - s * r_t.y(), s * r_t.x() + c * r_t.y(), r_t.z());
  const double rate = eo_.rotation_rate_rad_per_s();
  const Vec3 v_c(-rate * r_c.y(), rate * r_c.x(), 0.0);
  const Mat3 c2i_t = eo_.c2i().transpose();
  const Vec3 r_i_m = c2i_t * r_c;
  const Vec3 v_i_mps = diurnal_ ? Vec3(c2i_t * v_c) : Vec3::Zero();
  pob_au_ = earth_.pos_bary_au + r_i_m / kAuM;
  const Vec3 v_au_per_day = earth_.vel_bary_au_per_day + v_i_mps * (kSecondsPerDay / kAuM);
  v_c_ = v_au_per_day * (kLightTimeAuS / kSecondsPerDay);
  bm1_ = std::sqrt(1.0 - v_c_.squaredNorm());
  const Vec3 eh = earth_.pos_helio_au + r_i_m / kAuM;
  sun_obs_dist_au_ = eh.norm();
  sun_to_obs_unit_ = eh / sun_obs_dist_au_;
}

Vec3 sun_deflection(const Vec3& u, const Vec3& e, double em) {
  const double dlim = 1e-6 / std::fmax(em * em, 1.0);
  const double qdqpe = u.dot(u + e);
  const double w = kSunSchwarzschildRadiusAu / em / std::fmax(qdqpe, dlim);
  return u + w * u.cross(e.cross(u));
}

Vec3 relativistic_aberration(const Vec3& p1, const Vec3& v_c, double s_au, double bm1) {
  const double pdv = p1.dot(v_c);
  const double w1 = 1.0 + pdv / (1.0 + bm1);
  const double w2 = kSunSchwarzschildRadiusAu / s_au;
  const Vec3 p = p1 * bm1 + w1 * v_c + w2 * (v_c - pdv * p1);
  return p.normalized();
}

Vec3 ApparentPlace::direction_i(const Vec3& u) const {
  return relativistic_aberration(sun_deflection(u, sun_to_obs_unit_, sun_obs_dist_au_), v_c_,
                                 sun_obs_dist_au_, bm1_);
}

Vec3 ApparentPlace::star_i(const StarPlace& star) const {
  const double sr = std::sin(star.ra_rad), cr = std::cos(star.ra_rad);
  const double sd = std::sin(star.dec_rad), cd = std::cos(star.dec_rad);
  const Vec3 u(cr * cd, sr * cd, sd);
  // Space motion to the epoch with the Roemer delay, annual parallax (SOFA pmpx, no radial
  // velocity).
  const double dt_yr = pm_years_ + u.dot(pob_au_) * kLightTimeAuYears;
  const Vec3 pm = star.pmra_rad_per_yr * Vec3(-sr, cr, 0.0) +
                  star.pmdec_rad_per_yr * Vec3(-sd * cr, -sd * sr, cd);
  const Vec3 p = (u + dt_yr * pm - star.parallax_rad * pob_au_).normalized();
  return direction_i(p);
}

Vec3 ApparentPlace::star_f(const StarPlace& star) const { return eo_.c_fi() * star_i(star); }

}  // namespace dss::astro
