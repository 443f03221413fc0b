#include "erfa_log_generator.hpp"

#include <erfa.h>
#include <erfam.h>

#include <algorithm>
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

namespace {

struct FrameSetup {
  double utc1, utc2, xp, yp, dut1;
  Mat3 c_sf;
  double tx, ty;
  double ra0, dec0;
  Quat q_si;
};

FrameSetup setup_frame(const GeneratedSite& site, const GeneratedFrame& fr) {
  FrameSetup f;
  f.xp = site.xp_arcsec * ERFA_DAS2R;
  f.yp = site.yp_arcsec * ERFA_DAS2R;
  f.dut1 = site.dut1_s + fr.dut1_step_s;
  if (eraDtf2d("UTC", fr.year, fr.month, fr.day, fr.hour, fr.minute, fr.second, &f.utc1, &f.utc2) < 0) {
    throw std::runtime_error("eraDtf2d");
  }
  const Mat3 c_al = rot1(fr.gamma_rad) * rot2(fr.beta_rad);
  const Mat3 c_tf = c_ft_from_lat_lon(site.lat_rad, site.lon_rad).transpose();
  f.c_sf = site.c_sa * c_al * c_ln_nominal() * rot3(fr.heading_rad) * c_tf;
  angles_from_gravity_a(c_al * Vec3(0, 0, -1), f.tx, f.ty);
  const Vec3 b_t = c_tf * (f.c_sf.transpose() * Vec3::UnitZ());  // NED
  const double az0 = std::atan2(b_t.y(), b_t.x()), zd0 = std::acos(-b_t.z());
  eraAtoc13("A", az0, zd0, f.utc1, f.utc2, f.dut1, site.lon_rad, site.lat_rad, site.h_m, f.xp, f.yp,
            site.pressure_hpa, site.temp_c, site.rh, site.wavelength_um, &f.ra0, &f.dec0);
  double tai1, tai2, tt1, tt2, ut11, ut12, c2t[3][3];
  eraUtctai(f.utc1, f.utc2, &tai1, &tai2);
  eraTaitt(tai1, tai2, &tt1, &tt2);
  eraUtcut1(f.utc1, f.utc2, f.dut1, &ut11, &ut12);
  eraC2t06a(tt1, tt2, ut11, ut12, f.xp, f.yp, c2t);
  Mat3 c_fi;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c_fi(i, j) = c2t[i][j];
  f.q_si = Quat(Mat3(f.c_sf * c_fi));
  return f;
}

// Observed direction in F_S of a catalogue star (ERFA), or false when outside the field.
bool star_in_field(const GeneratedSite& site, const FrameSetup& f, double ra, double dec,
                   double pmra_mas, double pmdec_mas, double plx_mas, Vec3& s_s) {
  double aob, zob, hob, dob, rob, eo;
  eraAtco13(ra, dec, pmra_mas * ERFA_DMAS2R / std::cos(dec), pmdec_mas * ERFA_DMAS2R,
            plx_mas * 1e-3, 0.0, f.utc1, f.utc2, f.dut1, site.lon_rad, site.lat_rad, site.h_m,
            f.xp, f.yp, site.pressure_hpa, site.temp_c, site.rh, site.wavelength_um, &aob, &zob,
            &hob, &dob, &rob, &eo);
  s_s = f.c_sf * itrs_from_az_zd(aob, zob, site.lat_rad, site.lon_rad);
  return s_s.z() > 0 && std::fabs(std::atan2(s_s.x(), s_s.z())) <= 10.1 * ERFA_DD2R &&
         std::fabs(std::atan2(s_s.y(), s_s.z())) <= 7.6 * ERFA_DD2R;
}

std::string frame_line(const GeneratedFrame& fr, const FrameSetup& f,
                       const nlohmann::ordered_json& stars) {
  nlohmann::ordered_json line;
  char tbuf[40];
  std::snprintf(tbuf, sizeof tbuf, "%04d-%02d-%02dT%02d:%02d:%06.3fZ", fr.year, fr.month, fr.day,
                fr.hour, fr.minute, fr.second);
  line["t"] = tbuf;
  line["stars"] = stars;
  line["incl"] = {{"x_deg", f.tx * ERFA_DR2D}, {"y_deg", f.ty * ERFA_DR2D}, {"temp_c", 20.0}};
  line["q_si"] = {f.q_si.w(), f.q_si.x(), f.q_si.y(), f.q_si.z()};
  line["orientation"] = fr.orientation;
  return line.dump();
}

}  // namespace

void boresight_radec_deg(const GeneratedSite& site, const GeneratedFrame& fr, double& ra_deg,
                         double& dec_deg) {
  const FrameSetup f = setup_frame(site, fr);
  ra_deg = eraAnp(f.ra0) * ERFA_DR2D;
  dec_deg = f.dec0 * ERFA_DR2D;
}

std::string generate_log_line_from(const GeneratedSite& site, const GeneratedFrame& fr,
                                   const std::vector<CandidateStar>& candidates,
                                   const CandidateOptions& options) {
  const FrameSetup f = setup_frame(site, fr);
  std::vector<const CandidateStar*> sorted;
  for (const CandidateStar& c : candidates) sorted.push_back(&c);
  std::sort(sorted.begin(), sorted.end(),
            [](const CandidateStar* a, const CandidateStar* b) { return a->mag < b->mag; });
  nlohmann::ordered_json stars = nlohmann::ordered_json::array();
  for (const CandidateStar* c : sorted) {
    if (static_cast<int>(stars.size()) >= options.max_stars) break;
    Vec3 s_s;
    if (!star_in_field(site, f, c->ra_deg * ERFA_DD2R, c->dec_deg * ERFA_DD2R, c->pmra_mas_per_yr,
                       c->pmdec_mas_per_yr, c->plx_mas, s_s)) {
      continue;
    }
    nlohmann::ordered_json st;
    if (options.write_id) st["id"] = c->id;
    st["v"] = {s_s.x(), s_s.y(), s_s.z()};
    if (options.write_radec) {
      st["ra"] = c->ra_deg;
      st["dec"] = c->dec_deg;
      st["pmra"] = c->pmra_mas_per_yr;
      st["pmdec"] = c->pmdec_mas_per_yr;
      st["plx"] = c->plx_mas;
    }
    st["mag"] = c->mag;
    stars.push_back(st);
  }
  return frame_line(fr, f, stars);
}

std::string generate_log_line(const GeneratedSite& site, const GeneratedFrame& fr,
                              std::mt19937_64& rng, int n_stars) {
  const FrameSetup f = setup_frame(site, fr);
  nlohmann::ordered_json stars = nlohmann::ordered_json::array();
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int guard = 0;
  while (static_cast<int>(stars.size()) < n_stars && ++guard < 10000) {
    // A catalogue star near the field centre (tangent-plane offsets up to 12 deg).
    const double xi = 12.0 * ERFA_DD2R * u(rng), eta = 12.0 * ERFA_DD2R * u(rng);
    double ra, dec;
    eraTpsts(xi, eta, f.ra0, f.dec0, &ra, &dec);
    const double pmra_mas = 400.0 * u(rng), pmdec_mas = 400.0 * u(rng), plx_mas = 200.0 * u01(rng);
    Vec3 s_s;
    if (!star_in_field(site, f, ra, dec, pmra_mas, pmdec_mas, plx_mas, s_s)) continue;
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
  return frame_line(fr, f, stars);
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
