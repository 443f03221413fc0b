#include "erfa_log_generator.hpp"

#include <erfa.h>
#include <erfam.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"

namespace dss::test {

namespace {
Vec3 itrs_from_az_zd(double az, double zd, double lat, double lon) {
  const double sl = std::sin(lon), cl = std::cos(lon), sp = std::sin(lat), cp = std::cos(lat);
  const Vec3 north(-sp * cl, -sp * sl, cp), east(-sl, cl, 0.0), up(cp * cl, cp * sl, sp);
  return std::sin(zd) * (std::cos(az) * north + std::sin(az) * east) + std::cos(zd) * up;
}
}  // namespace

std::string generate_log_line(const GeneratedSite& site, const GeneratedFrame& fr,
                              std::mt19937_64& rng, int n_stars) {
  const double xp = site.xp_arcsec * ERFA_DAS2R, yp = site.yp_arcsec * ERFA_DAS2R;
  double utc1, utc2;
  if (eraDtf2d("UTC", fr.year, fr.month, fr.day, fr.hour, fr.minute, fr.second, &utc1, &utc2) < 0) {
    throw std::runtime_error("eraDtf2d");
  }
  // Attitude: C_SF = C_SA C_AL C_LN C_NT C_TF.
  const Mat3 c_al = rot1(fr.gamma_rad) * rot2(fr.beta_rad);
  const Mat3 c_tf = c_ft_from_lat_lon(site.lat_rad, site.lon_rad).transpose();
  const Mat3 c_sf = site.c_sa * c_al * c_ln_nominal() * rot3(fr.heading_rad) * c_tf;
  const Vec3 g_a = c_al * Vec3(0, 0, -1);
  double tx, ty;
  angles_from_gravity_a(g_a, tx, ty);

  // Field centre (observed az/zd of the boresight) -> ICRS, by ERFA.
  const Vec3 b_t = c_tf * (c_sf.transpose() * Vec3::UnitZ());  // NED
  const double az0 = std::atan2(b_t.y(), b_t.x()), zd0 = std::acos(-b_t.z());
  double ra0, dec0;
  eraAtoc13("A", az0, zd0, utc1, utc2, site.dut1_s + fr.dut1_step_s, site.lon_rad, site.lat_rad, site.h_m, xp, yp,
            site.pressure_hpa, site.temp_c, site.rh, site.wavelength_um, &ra0, &dec0);

  // C_SI for q_si: C_SF C_FI with ERFA's C_FI.
  double tai1, tai2, tt1, tt2, ut11, ut12, c2t[3][3];
  eraUtctai(utc1, utc2, &tai1, &tai2);
  eraTaitt(tai1, tai2, &tt1, &tt2);
  const double dut1 = site.dut1_s + fr.dut1_step_s;
  eraUtcut1(utc1, utc2, dut1, &ut11, &ut12);
  eraC2t06a(tt1, tt2, ut11, ut12, xp, yp, c2t);
  Mat3 c_fi;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c_fi(i, j) = c2t[i][j];
  const Quat q_si(Mat3(c_sf * c_fi));

  nlohmann::ordered_json line;
  char tbuf[40];
  std::snprintf(tbuf, sizeof tbuf, "%04d-%02d-%02dT%02d:%02d:%06.3fZ", fr.year, fr.month, fr.day,
                fr.hour, fr.minute, fr.second);
  line["t"] = tbuf;
  nlohmann::ordered_json stars = nlohmann::ordered_json::array();
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int guard = 0;
  while (static_cast<int>(stars.size()) < n_stars && ++guard < 10000) {
    // A catalogue star near the field centre (tangent-plane offsets up to 12 deg).
    const double xi = 12.0 * ERFA_DD2R * u(rng), eta = 12.0 * ERFA_DD2R * u(rng);
    double ra, dec;
    eraTpsts(xi, eta, ra0, dec0, &ra, &dec);
    const double pmra_mas = 400.0 * u(rng), pmdec_mas = 400.0 * u(rng), plx_mas = 200.0 * u01(rng);
    double aob, zob, hob, dob, rob, eo;
    eraAtco13(ra, dec, pmra_mas * ERFA_DMAS2R / std::cos(dec), pmdec_mas * ERFA_DMAS2R,
              plx_mas * 1e-3, 0.0, utc1, utc2, site.dut1_s + fr.dut1_step_s, site.lon_rad, site.lat_rad, site.h_m,
              xp, yp, site.pressure_hpa, site.temp_c, site.rh, site.wavelength_um, &aob, &zob,
              &hob, &dob, &rob, &eo);
    const Vec3 s_s = c_sf * itrs_from_az_zd(aob, zob, site.lat_rad, site.lon_rad);
    if (s_s.z() <= 0 || std::fabs(std::atan2(s_s.x(), s_s.z())) > 10.1 * ERFA_DD2R ||
        std::fabs(std::atan2(s_s.y(), s_s.z())) > 7.6 * ERFA_DD2R) {
      continue;
    }
    nlohmann::ordered_json st;
    st["id"] = 100000 + static_cast<int>(stars.size());
    st["v"] = {s_s.x(), s_s.y(), s_s.z()};
    st["ra"] = eraAnp(ra) * ERFA_DR2D;
    st["dec"] = dec * ERFA_DR2D;
    st["pmra"] = pmra_mas;
    st["pmdec"] = pmdec_mas;
    st["plx"] = plx_mas;
    st["mag"] = 5.0;
    stars.push_back(st);
  }
  line["stars"] = stars;
  line["incl"] = {{"x_deg", tx * ERFA_DR2D}, {"y_deg", ty * ERFA_DR2D}, {"temp_c", 20.0}};
  line["q_si"] = {q_si.w(), q_si.x(), q_si.y(), q_si.z()};
  line["orientation"] = fr.orientation;
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
}

std::string generate_config(const GeneratedSite& site) {
  nlohmann::ordered_json c;
  c["c_sa"] = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) c["c_sa"].push_back({site.c_sa(r, 0), site.c_sa(r, 1), site.c_sa(r, 2)});
  c["eop"] = {{"dut1_s", site.dut1_s}, {"xp_arcsec", site.xp_arcsec}, {"yp_arcsec", site.yp_arcsec},
              {"dx_mas", 0}, {"dy_mas", 0}};
  c["atmosphere"] = {{"pressure_hpa", site.pressure_hpa}, {"temp_c", site.temp_c}, {"rh", site.rh},
                     {"wavelength_um", site.wavelength_um}};
  c["noise"] = {{"sigma_star_arcsec", 7.2}, {"sigma_incl_arcsec", 3.6}};
  return c.dump();
}

}  // namespace dss::test
