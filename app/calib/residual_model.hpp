#pragma once
// The calibration residual, templated on the scalar so that Ceres can differentiate it
// automatically (T = double or ceres::Jet):
//   e_i = s~_S,i^T C_SA g~_A(theta~, T; r_x, r_y, S, K_S, K_Z) - s_F,i(t + dt)^T g_F(phi - dphi, lambda)
// The inclinometer chain follows docs/conventions.md step by step (eq. 56 -> 7 -> 53 -> 6) exactly as
// dss::gravity_a_from_reading does for doubles; the tests hold the two equal to 1e-15, and every
// double-only path (fixes, metrics) calls the core itself. s_F(t + dt) turns s_F(t) about the
// CIP by the body's rotation over dt (eq. 54, turned about the CIP rather than ITRS z; on Mars
// and the Moon the pole of their IAU model at the body's dW/dt, docs/bodies.md).
#include <ceres/rotation.h>

#include <cmath>

#include "calib/campaign.hpp"
#include "calib/parameters.hpp"

namespace dss::calib {

template <typename T>
struct Vec3T {
  T v[3];
};

// eq. 56 for one axis.
template <typename T>
T corrected_angle_t(double theta_raw_rad, double temp_c, const T& s, const T& k_s, const T& k_z,
                    double t_cal_c) {
  const double dtc = temp_c - t_cal_c;
  return s * theta_raw_rad * (T(1.0) + k_s * dtc) + k_z * dtc;
}

// C(r) n = exp(-[r]x) n (eq. 53, passive): the active rotation of n by -r.
template <typename T>
Vec3T<T> misalign_t(const T r[3], const Vec3T<T>& n) {
  const T minus_r[3] = {-r[0], -r[1], -r[2]};
  Vec3T<T> out;
  ceres::AngleAxisRotatePoint(minus_r, n.v, out.v);
  return out;
}

// The whole chain. p is the 14-vector of kParamNames.
template <typename T>
Vec3T<T> gravity_a_t(const InclinometerReading& r, double t_cal_c, const T* p) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T tx = corrected_angle_t(r.x_rad, r.temp_c, p[kSx], p[kKSx], p[kKZx], t_cal_c);
  const T ty = corrected_angle_t(r.y_rad, r.temp_c, p[kSy], p[kKSy], p[kKZy], t_cal_c);
  const Vec3T<T> nx_bar{{T(0.0), cos(tx), -sin(tx)}};  // eq. 7
  const Vec3T<T> ny_bar{{cos(ty), T(0.0), sin(ty)}};
  const Vec3T<T> nx = misalign_t(p + kRx1, nx_bar);  // eq. 53
  const Vec3T<T> ny = misalign_t(p + kRy1, ny_bar);
  const T c0 = nx.v[1] * ny.v[2] - nx.v[2] * ny.v[1];  // eq. 6
  const T c1 = nx.v[2] * ny.v[0] - nx.v[0] * ny.v[2];
  const T c2 = nx.v[0] * ny.v[1] - nx.v[1] * ny.v[0];
  const T inv = T(1.0) / sqrt(c0 * c0 + c1 * c1 + c2 * c2);
  return Vec3T<T>{{c0 * inv, c1 * inv, c2 * inv}};
}

// s_F(t + dt) from s_F(t): the planet turns east about the CIP, so in F_F a fixed star turns by
// -omega dt about the CIP axis (for the axis z this is R3(omega dt) s, the form of eq. 54).
template <typename T>
Vec3T<T> advance_about_cip_t(const Vec3& s_f, const Vec3& cip_f, double omega_rad_per_s,
                             const T& dt_s) {
  const T angle = -omega_rad_per_s * dt_s;
  const T aa[3] = {angle * cip_f.x(), angle * cip_f.y(), angle * cip_f.z()};
  const T pt[3] = {T(s_f.x()), T(s_f.y()), T(s_f.z())};
  Vec3T<T> out;
  ceres::AngleAxisRotatePoint(aa, pt, out.v);
  return out;
}

// eq. 13 at the latitude the sextant solves for, phi_site - dphi (eq. 55). The site is a
// constant (L = double) for the known-site fit and a parameter (L = T) for the free-site fit.
template <typename T, typename L>
Vec3T<T> gravity_f_t(const L& lat_site_rad, const L& lon_rad, const T& dphi_rad) {
  using std::cos;
  using std::sin;
  const T lat = T(lat_site_rad) - dphi_rad;
  const L cl = cos(lon_rad), sl = sin(lon_rad);
  return Vec3T<T>{{-cl * cos(lat), -sl * cos(lat), -sin(lat)}};
}

// The frame's residuals e_i (dimensionless, eq. 14), one per star, written to e[0..n). The
// turn about the CIP is applied to g_F instead of every star: (R s_F) . g_F = s_F . (R^T g_F),
// with R^T the turn by +omega dt, so each star costs two dot products.
// lat_lon_rad = {site latitude, site longitude}.
template <typename T, typename L>
void frame_residuals_t(const CalFrame& f, const L* lat_lon_rad, const CalSetup& setup,
                       double t_cal_c, const T* p, T* e) {
  using std::cos;
  using std::sin;
  const Mat3& c_sa = setup.c_sa;
  const Vec3T<T> g_a = gravity_a_t(f.incl, t_cal_c, p);
  T g_s[3];
  for (int r = 0; r < 3; ++r) {
    g_s[r] = c_sa(r, 0) * g_a.v[0] + c_sa(r, 1) * g_a.v[1] + c_sa(r, 2) * g_a.v[2];
  }
  const Vec3T<T> g_f = gravity_f_t(lat_lon_rad[0], lat_lon_rad[1], p[kDphi]);
  const T a = setup.rotation_rate_rad_per_s * p[kDt];  // R^T: +omega dt about the CIP (Rodrigues)
  const T ca = cos(a), sa = sin(a);
  const Vec3& k = f.cip_f;
  const T kg = k.x() * g_f.v[0] + k.y() * g_f.v[1] + k.z() * g_f.v[2];
  const T kxg[3] = {k.y() * g_f.v[2] - k.z() * g_f.v[1], k.z() * g_f.v[0] - k.x() * g_f.v[2],
                    k.x() * g_f.v[1] - k.y() * g_f.v[0]};
  T h[3];
  for (int r = 0; r < 3; ++r) h[r] = g_f.v[r] * ca + kxg[r] * sa + k(r) * kg * (T(1.0) - ca);
  for (std::size_t i = 0; i < f.stars.size(); ++i) {
    const CalStar& s = f.stars[i];
    const T meas = s.s_s.x() * g_s[0] + s.s_s.y() * g_s[1] + s.s_s.z() * g_s[2];
    const T pred = s.s_f.x() * h[0] + s.s_f.y() * h[1] + s.s_f.z() * h[2];
    e[i] = meas - pred;
  }
}

// The same at a known site.
template <typename T>
void frame_residuals_t(const CalFrame& f, const CalSite& site, const CalSetup& setup,
                       double t_cal_c, const T* p, T* e) {
  const double lat_lon_rad[2] = {site.lat_rad, site.lon_rad};
  frame_residuals_t(f, lat_lon_rad, setup, t_cal_c, p, e);
}

}  // namespace dss::calib
