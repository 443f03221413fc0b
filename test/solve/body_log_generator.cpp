#include "body_log_generator.hpp"

#include <erfa.h>
#include <erfam.h>

#include <cmath>
#include <cstdio>

#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"

namespace dss::test {

namespace {

Vec3 vec(const nlohmann::json& a) { return Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); }

// Point at planetographic latitude phi, longitude lon, height h on the ellipsoid (a, b).
Vec3 ellipsoid_point(double a, double b, double phi, double lon, double h) {
  const double e2 = 1.0 - (b * b) / (a * a);
  const double n = a / std::sqrt(1.0 - e2 * std::sin(phi) * std::sin(phi));
  return Vec3((n + h) * std::cos(phi) * std::cos(lon), (n + h) * std::cos(phi) * std::sin(lon),
              (n * (1.0 - e2) + h) * std::sin(phi));
}

struct Frame {
  Mat3 c_fi, c_sf;
  Vec3 up_f;             // ellipsoid normal
  Vec3 pob_au, v_c;      // observer barycentric position (au), velocity / c
  Vec3 sun_to_obs;
  double sun_dist_au = 1.0, bm1 = 1.0, pm_years = 0.0;
  double tx = 0.0, ty = 0.0;
};

Frame setup(const BodySite& site, const BodyEpoch& ep, const BodyFrame& fr) {
  Frame f;
  const double u = fr.offset_s / 60.0;
  const double ra = ep.ra_deg[0] + u * (ep.ra_deg[1] - ep.ra_deg[0]);
  const double dec = ep.dec_deg[0] + u * (ep.dec_deg[1] - ep.dec_deg[0]);
  const double w = std::fmod(ep.w_deg[0], 360.0) + u * (ep.w_deg[1] - ep.w_deg[0]);
  const double omega_rad_s = (ep.w_deg[1] - ep.w_deg[0]) * ERFA_DD2R / 60.0;
  double r[3][3];
  eraIr(r);
  eraRz((90.0 + ra) * ERFA_DD2R, r);
  eraRx((90.0 - dec) * ERFA_DD2R, r);
  eraRz(w * ERFA_DD2R, r);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.c_fi(i, j) = r[i][j];
  const double phi = planetographic_of(site);
  const Vec3 r_f = ellipsoid_point(site.a_m, site.b_m, phi, site.lon_rad, site.h_m);
  const Vec3 r_i_au = f.c_fi.transpose() * r_f / ERFA_DAU;
  const Vec3 v_rot_f(-omega_rad_s * r_f.y(), omega_rad_s * r_f.x(), 0.0);
  const Vec3 v_i_au_d = f.c_fi.transpose() * v_rot_f * (ERFA_DAYSEC / ERFA_DAU);
  const Vec3 vel = ep.vel_au_per_day + v_i_au_d;  // body velocity held over the minute
  const double dt_days = fr.offset_s / ERFA_DAYSEC;
  f.pob_au = ep.pos_au + ep.vel_au_per_day * dt_days + r_i_au;
  f.v_c = vel * (ERFA_AULT / ERFA_DAYSEC);
  f.bm1 = std::sqrt(1.0 - f.v_c.squaredNorm());
  const Vec3 sh = f.pob_au - ep.sun_pos_au;
  f.sun_dist_au = sh.norm();
  f.sun_to_obs = sh / f.sun_dist_au;
  f.pm_years = (ep.tdb_days + dt_days) / ERFA_DJY;
  f.up_f = Vec3(std::cos(phi) * std::cos(site.lon_rad), std::cos(phi) * std::sin(site.lon_rad), std::sin(phi));
  const Mat3 c_al = rot1(fr.gamma_rad) * rot2(fr.beta_rad);
  const Mat3 c_tf = c_ft_from_lat_lon(phi, site.lon_rad).transpose();
  f.c_sf = site.c_sa * c_al * c_ln_nominal() * rot3(fr.heading_rad) * c_tf;
  angles_from_gravity_a(c_al * Vec3(0, 0, -1), f.tx, f.ty);
  return f;
}

// Observed zenith distance for a true one: z_obs + A tan z_obs + B tan^3 z_obs = z_true.
double observed_zenith(double z_true, double a, double b) {
  double z = z_true;
  for (int k = 0; k < 20; ++k) {
    const double t = std::tan(z), sec2 = 1.0 + t * t;
    const double f = z + a * t + b * t * t * t - z_true;
    z -= f / (1.0 + a * sec2 + 3.0 * b * t * t * sec2);
  }
  return z;
}

Vec3 refract(const BodySite& site, const Vec3& s_f, const Vec3& up) {
  if (site.pressure_hpa <= 0.0) return s_f;
  const double a = 441e-6 * (site.pressure_hpa / 1013.25) * (273.15 / (site.temp_c + 273.15));
  const double b = -a * (11.0 / 3389.5 - a / 2.0);
  const double z_true = std::acos(std::fmin(1.0, s_f.dot(up)));
  const Vec3 horiz = (s_f - s_f.dot(up) * up).normalized();
  const double z_obs = observed_zenith(z_true, a, b);
  return std::cos(z_obs) * up + std::sin(z_obs) * horiz;
}

// The apparent (observed) direction in F_F of an ICRS star.
Vec3 star_f(const BodySite& site, const Frame& f, double ra, double dec, double pmra_mas,
            double pmdec_mas, double plx_mas) {
  double pob[3] = {f.pob_au.x(), f.pob_au.y(), f.pob_au.z()}, pco[3], p1[3], ppr[3];
  eraPmpx(ra, dec, pmra_mas * ERFA_DMAS2R / std::cos(dec), pmdec_mas * ERFA_DMAS2R, plx_mas * 1e-3,
          0.0, f.pm_years, pob, pco);
  double e[3] = {f.sun_to_obs.x(), f.sun_to_obs.y(), f.sun_to_obs.z()};
  eraLdsun(pco, e, f.sun_dist_au, p1);
  double v[3] = {f.v_c.x(), f.v_c.y(), f.v_c.z()};
  eraAb(p1, v, f.sun_dist_au, f.bm1, ppr);
  const Vec3 s_f = f.c_fi * Vec3(ppr[0], ppr[1], ppr[2]);
  return refract(site, s_f, f.up_f);
}

std::string utc_plus(const std::string& utc, double offset_s) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17s%06.3fZ", utc.c_str(), offset_s);  // "YYYY-MM-DDTHH:MM:" + ss.sss
  return buf;
}

}  // namespace

double planetographic_of(const BodySite& site) {
  // Newton on the planetocentric latitude of the point (phi, h) as a function of phi.
  double phi = site.lat_centric_rad;
  for (int k = 0; k < 30; ++k) {
    const Vec3 p = ellipsoid_point(site.a_m, site.b_m, phi, 0.0, site.h_m);
    const double err = std::atan2(p.z(), p.x()) - site.lat_centric_rad;
    phi -= err;  // d(centric)/d(phi) is within e^2 of 1
    if (std::fabs(err) < 1e-16) break;
  }
  return phi;
}

BodyEpoch body_epoch_from_fixture(const nlohmann::json& e) {
  BodyEpoch ep;
  ep.utc = e["utc"].get<std::string>();
  const auto& at = e["at"];
  const auto& later = e["later"];
  ep.tdb_days = at["tdb_days"].get<double>();
  ep.ra_deg[0] = at["ra_deg"].get<double>();
  ep.ra_deg[1] = later["ra_deg"].get<double>();
  ep.dec_deg[0] = at["dec_deg"].get<double>();
  ep.dec_deg[1] = later["dec_deg"].get<double>();
  ep.w_deg[0] = at["w_deg"].get<double>();
  ep.w_deg[1] = later["w_deg"].get<double>();
  ep.pos_au = vec(at["pos_au"]);
  ep.vel_au_per_day = vec(at["vel_au_per_day"]);
  ep.sun_pos_au = vec(at["sun_pos_au"]);
  return ep;
}

std::string generate_body_log_line(const BodySite& site, const BodyEpoch& ep, const BodyFrame& fr,
                                   std::mt19937_64& rng, int n_stars) {
  const Frame f = setup(site, ep, fr);
  // The boresight's ICRS direction, to draw stars around it.
  const Vec3 b_i = f.c_fi.transpose() * (f.c_sf.transpose() * Vec3::UnitZ());
  double b[3] = {b_i.x(), b_i.y(), b_i.z()}, ra0, dec0;
  eraC2s(b, &ra0, &dec0);
  nlohmann::ordered_json stars = nlohmann::ordered_json::array();
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  for (int guard = 0; static_cast<int>(stars.size()) < n_stars && guard < 10000; ++guard) {
    const double xi = 12.0 * ERFA_DD2R * u(rng), eta = 12.0 * ERFA_DD2R * u(rng);
    double ra, dec;
    eraTpsts(xi, eta, ra0, dec0, &ra, &dec);
    const double pmra = 400.0 * u(rng), pmdec = 400.0 * u(rng), plx = 200.0 * u01(rng);
    const Vec3 s_s = f.c_sf * star_f(site, f, ra, dec, pmra, pmdec, plx);
    if (!(s_s.z() > 0 && std::fabs(std::atan2(s_s.x(), s_s.z())) <= 10.1 * ERFA_DD2R &&
          std::fabs(std::atan2(s_s.y(), s_s.z())) <= 7.6 * ERFA_DD2R))
      continue;
    nlohmann::ordered_json st;
    st["id"] = 200000 + static_cast<int>(stars.size());
    st["v"] = {s_s.x(), s_s.y(), s_s.z()};
    st["ra"] = eraAnp(ra) * ERFA_DR2D;
    st["dec"] = dec * ERFA_DR2D;
    st["pmra"] = pmra;
    st["pmdec"] = pmdec;
    st["plx"] = plx;
    st["mag"] = 5.0;
    stars.push_back(st);
  }
  const Quat q_si(Mat3(f.c_sf * f.c_fi));
  nlohmann::ordered_json line;
  line["t"] = utc_plus(ep.utc, fr.offset_s);
  line["stars"] = stars;
  line["incl"] = {{"x_deg", f.tx * ERFA_DR2D}, {"y_deg", f.ty * ERFA_DR2D}, {"temp_c", 20.0}};
  line["q_si"] = {q_si.w(), q_si.x(), q_si.y(), q_si.z()};
  line["orientation"] = fr.orientation;
  return line.dump();
}

std::string generate_body_config(const BodySite& site) {
  nlohmann::ordered_json c;
  c["c_sa"] = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) c["c_sa"].push_back({site.c_sa(r, 0), site.c_sa(r, 1), site.c_sa(r, 2)});
  c["atmosphere"] = {{"pressure_hpa", site.pressure_hpa}, {"temp_c", site.temp_c}};
  c["noise"] = {{"sigma_star_arcsec", 7.2}, {"sigma_incl_arcsec", 3.6}};
  c["body"] = site.body;
  c["height_m"] = site.h_m;
  return c.dump();
}

}  // namespace dss::test
