#include "calib/campaign_json.hpp"

#include "calib/result_json.hpp"

namespace dss::calib {

using nlohmann::ordered_json;

ordered_json campaign_to_json(const Campaign& c, const CalibrationParams& start,
                              const ParamMask& fit, const std::vector<std::vector<bool>>& inlier) {
  ordered_json j;
  j["site"] = {{"lat_rad", c.site.lat_rad}, {"lon_rad", c.site.lon_rad}, {"h_m", c.site.h_m}};
  ordered_json csa = ordered_json::array();
  for (int r = 0; r < 3; ++r) csa.push_back({c.setup.c_sa(r, 0), c.setup.c_sa(r, 1), c.setup.c_sa(r, 2)});
  j["c_sa"] = csa;
  j["noise"] = {{"sigma_star_rad", c.setup.noise.sigma_star_rad},
                {"sigma_incl_rad", c.setup.noise.sigma_incl_rad}};
  j["earth_rate_rad_per_s"] = kEarthRateRadPerS;
  j["rotation_rate_rad_per_s"] = c.setup.rotation_rate_rad_per_s;  // the body's, which the fit uses
  j["names"] = kParamNames;
  j["start"] = start.x;
  j["t_cal_c"] = start.t_cal_c;
  j["fit"] = fit;
  ordered_json frames = ordered_json::array();
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const CalFrame& f = c.frames[k];
    ordered_json jf;
    jf["orientation"] = f.orientation;
    jf["incl"] = {f.incl.x_rad, f.incl.y_rad, f.incl.temp_c};
    jf["cip_f"] = {f.cip_f.x(), f.cip_f.y(), f.cip_f.z()};
    ordered_json ss = ordered_json::array(), sf = ordered_json::array();
    for (std::size_t i = 0; i < f.stars.size(); ++i) {
      if (!inlier.empty() && (inlier[k].empty() || !inlier[k][i])) continue;
      ss.push_back({f.stars[i].s_s.x(), f.stars[i].s_s.y(), f.stars[i].s_s.z()});
      sf.push_back({f.stars[i].s_f.x(), f.stars[i].s_f.y(), f.stars[i].s_f.z()});
    }
    if (ss.empty()) continue;
    jf["s_s"] = ss;
    jf["s_f"] = sf;
    frames.push_back(jf);
  }
  j["frames"] = frames;
  return j;
}

}  // namespace dss::calib
