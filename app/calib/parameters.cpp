#include "calib/parameters.hpp"

#include <utility>
#include <vector>

namespace dss::calib {

InclinometerCalibration CalibrationParams::inclinometer() const {
  InclinometerCalibration c;
  c.r_x_rad = Vec3(x[kRx1], x[kRx2], x[kRx3]);
  c.r_y_rad = Vec3(x[kRy1], x[kRy2], x[kRy3]);
  c.scale[0] = x[kSx];
  c.scale[1] = x[kSy];
  c.k_scale_per_c[0] = x[kKSx];
  c.k_scale_per_c[1] = x[kKSy];
  c.k_zero_rad_per_c[0] = x[kKZx];
  c.k_zero_rad_per_c[1] = x[kKZy];
  c.t_cal_c = t_cal_c;
  return c;
}

CalibrationParams CalibrationParams::from_inclinometer(const InclinometerCalibration& c,
                                                       double dt_s, double dphi_rad) {
  CalibrationParams p;
  for (int i = 0; i < 3; ++i) {
    p.x[static_cast<std::size_t>(kRx1 + i)] = c.r_x_rad(i);
    p.x[static_cast<std::size_t>(kRy1 + i)] = c.r_y_rad(i);
  }
  p.x[kDt] = dt_s;
  p.x[kDphi] = dphi_rad;
  p.x[kSx] = c.scale[0];
  p.x[kSy] = c.scale[1];
  p.x[kKSx] = c.k_scale_per_c[0];
  p.x[kKSy] = c.k_scale_per_c[1];
  p.x[kKZx] = c.k_zero_rad_per_c[0];
  p.x[kKZy] = c.k_zero_rad_per_c[1];
  p.t_cal_c = c.t_cal_c;
  return p;
}

ParamMask level_unobservable_params() {
  ParamMask m{};
  for (int i : {kSx, kSy, kKSx, kKSy, kRx2, kRy1, kRx3, kRy3}) m[static_cast<std::size_t>(i)] = true;
  return m;
}

namespace {

bool add_name(std::string_view name, ParamMask& m) {
  static const std::vector<std::pair<std::string_view, std::vector<int>>> groups = {
      {"r_x", {kRx1, kRx2, kRx3}}, {"r_y", {kRy1, kRy2, kRy3}}, {"S", {kSx, kSy}},
      {"K_S", {kKSx, kKSy}},       {"K_Z", {kKZx, kKZy}}};
  for (int i = 0; i < kNumParams; ++i) {
    if (kParamNames[static_cast<std::size_t>(i)] == name) {
      m[static_cast<std::size_t>(i)] = true;
      return true;
    }
  }
  for (const auto& [g, idx] : groups) {
    if (g == name) {
      for (int i : idx) m[static_cast<std::size_t>(i)] = true;
      return true;
    }
  }
  return false;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

bool parse_param_list(std::string_view list, ParamMask& out, std::string& error) {
  ParamMask m{};
  bool any = false;
  while (true) {
    const std::size_t comma = list.find(',');
    const std::string_view name = trim(list.substr(0, comma));
    if (!name.empty()) {
      if (!add_name(name, m)) {
        error = "unknown parameter '" + std::string(name) + "'";
        return false;
      }
      any = true;
    }
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  if (!any) {
    error = "empty parameter list";
    return false;
  }
  out = m;
  return true;
}

ParamMask complement(const ParamMask& m) {
  ParamMask c;
  for (std::size_t i = 0; i < m.size(); ++i) c[i] = !m[i];
  return c;
}

int count_fitted(const ParamMask& m) {
  int n = 0;
  for (bool b : m) n += b ? 1 : 0;
  return n;
}

}  // namespace dss::calib
