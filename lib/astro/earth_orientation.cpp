#include "astro/earth_orientation.hpp"

#include <cmath>

#include "astro/fundamental_arguments.hpp"
#include "core/rotations.hpp"

namespace dss::astro {

namespace {

struct SeriesTerm {
  int nfa[8];  // l, l', F, D, Omega, L_Ve, L_E, p_A
  double s, c;  // arcsec
};
#include "astro/tables/cio_s06_terms.inc"

template <std::size_t N>
double series(const SeriesTerm (&terms)[N], const double (&fa)[8]) {
  double w = 0.0;
  for (std::size_t i = N; i-- > 0;) {
    double a = 0.0;
    for (int j = 0; j < 8; ++j) a += terms[i].nfa[j] * fa[j];
    w += terms[i].s * std::sin(a) + terms[i].c * std::cos(a);
  }
  return w;
}

}  // namespace

double earth_rotation_angle(const JulianDate& ut1) {
  // ERA = 2 pi (0.7790572732640 + 1.00273781191135448 Tu); the whole days drop out exactly.
  const double tu = ut1.days_since_j2000();
  const double f = std::fmod(ut1.jd1, 1.0) + std::fmod(ut1.jd2, 1.0);
  double era = std::fmod(kTwoPi * (f + 0.7790572732640 + 0.00273781191135448 * tu), kTwoPi);
  if (era < 0.0) era += kTwoPi;
  return era;
}

double tio_locator_s_prime(const JulianDate& tt) {
  return -47e-6 * tt.centuries_since_j2000() * kRadPerArcsec;
}

double mean_obliquity_iau2006(const JulianDate& tt) {
  const double t = tt.centuries_since_j2000();
  return (84381.406 +
          (-46.836769 + (-0.0001831 + (0.00200340 + (-0.000000576 + (-0.0000000434) * t) * t) * t) * t) * t) *
         kRadPerArcsec;
}

double cio_locator_s(const JulianDate& tt, double x, double y) {
  const double t = tt.centuries_since_j2000();
  const double fa[8] = {fa::mean_anomaly_moon(t),          fa::mean_anomaly_sun(t),
                        fa::mean_argument_latitude_moon(t), fa::mean_elongation_moon_sun(t),
                        fa::mean_longitude_node_moon(t),    fa::mean_longitude_venus(t),
                        fa::mean_longitude_earth(t),        fa::general_precession_longitude(t)};
  const double w0 = 94.00e-6 + series(kS0, fa);
  const double w1 = 3808.65e-6 + series(kS1, fa);
  const double w2 = -122.68e-6 + series(kS2, fa);
  const double w3 = -72574.11e-6 + series(kS3, fa);
  const double w4 = 27.98e-6 + series(kS4, fa);
  const double w5 = 15.62e-6;
  return (w0 + (w1 + (w2 + (w3 + (w4 + w5 * t) * t) * t) * t) * t) * kRadPerArcsec - x * y / 2.0;
}

Mat3 bias_precession_nutation(const JulianDate& tt, NutationFn nutation) {
  const double t = tt.centuries_since_j2000();
  // IAU 2006 bias-precession, Fukushima-Williams angles.
  const double gamb = (-0.052928 + (10.556378 + (0.4932044 + (-0.00031238 + (-0.000002788 + 0.0000000260 * t) * t) * t) * t) * t) *
                      kRadPerArcsec;
  const double phib = (84381.412819 + (-46.811016 + (0.0511268 + (0.00053289 + (-0.000000440 - 0.0000000176 * t) * t) * t) * t) * t) *
                      kRadPerArcsec;
  const double psib = (-0.041775 + (5038.481484 + (1.5584175 + (-0.00018522 + (-0.000026452 - 0.0000000148 * t) * t) * t) * t) * t) *
                      kRadPerArcsec;
  const double epsa = mean_obliquity_iau2006(tt);
  double dp = 0.0, de = 0.0;
  nutation(tt, dp, de);
  // IAU 2006 adjustments of the IAU 2000 nutation (J2 rate and the precession's obliquity).
  const double fj2 = -2.7774e-6 * t;
  dp += dp * (0.4697e-6 + fj2);
  de += de * fj2;
  return rot1(-(epsa + de)) * rot3(-(psib + dp)) * rot1(phib) * rot3(gamb);
}

CipCoordinates cip_coordinates(const JulianDate& tt, double dx_rad, double dy_rad,
                               NutationFn nutation) {
  const Mat3 npb = bias_precession_nutation(tt, nutation);
  CipCoordinates c;
  c.x = npb(2, 0) + dx_rad;
  c.y = npb(2, 1) + dy_rad;
  c.s = cio_locator_s(tt, c.x, c.y);
  return c;
}

Mat3 c2i_from_xys(double x, double y, double s) {
  const double r2 = x * x + y * y;
  const double e = r2 > 0.0 ? std::atan2(y, x) : 0.0;
  const double d = std::atan(std::sqrt(r2 / (1.0 - r2)));
  return rot3(-(e + s)) * rot2(d) * rot3(e);
}

Mat3 polar_motion_matrix(double xp_rad, double yp_rad, double s_prime_rad) {
  return rot1(-yp_rad) * rot2(-xp_rad) * rot3(s_prime_rad);
}

Status EarthOrientation::compute(const JulianDate& tt, const JulianDate& ut1,
                                 const EarthOrientationParams& eop, NutationFn nutation) {
  if (!std::isfinite(tt.jd1) || !std::isfinite(tt.jd2) || !std::isfinite(ut1.jd1) ||
      !std::isfinite(ut1.jd2) || !std::isfinite(eop.xp_rad) || !std::isfinite(eop.yp_rad) ||
      !std::isfinite(eop.dx_rad) || !std::isfinite(eop.dy_rad) || nutation == nullptr) {
    return Status::kInvalidInput;
  }
  cip_ = cip_coordinates(tt, eop.dx_rad, eop.dy_rad, nutation);
  c2i_ = c2i_from_xys(cip_.x, cip_.y, cip_.s);
  w_ = polar_motion_matrix(eop.xp_rad, eop.yp_rad, tio_locator_s_prime(tt));
  era_rad_ = earth_rotation_angle(ut1);
  rate_rad_per_s_ = kEraRateRadPerS;
  c_fi_ = w_ * rot3(era_rad_) * c2i_;
  return Status::kOk;
}

void EarthOrientation::set_iau_rotation(const Mat3& node_matrix, double w_rad, double rate_rad_per_s) {
  cip_ = CipCoordinates{};
  c2i_ = node_matrix;
  w_ = Mat3::Identity();
  era_rad_ = std::fmod(w_rad, kTwoPi);
  if (era_rad_ < 0.0) era_rad_ += kTwoPi;
  rate_rad_per_s_ = rate_rad_per_s;
  c_fi_ = rot3(era_rad_) * c2i_;
}

Mat3 EarthOrientation::cip_rotation(double angle_rad) const {
  return w_ * rot3(angle_rad) * w_.transpose();
}

Vec3 EarthOrientation::rotate_about_cip(const Vec3& v_f, double angle_rad) const {
  // In TIRS the CIP is z: turn there, then back to ITRS.
  const Vec3 t = w_.transpose() * v_f;
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return w_ * Vec3(c * t.x() + s * t.y(), -s * t.x() + c * t.y(), t.z());
}

Mat3 EarthOrientation::c_fi_advanced(double dt_s) const {
  return w_ * rot3(era_rad_ + rate_rad_per_s_ * dt_s) * c2i_;
}

void EarthOrientation::advance(double dt_s) {
  era_rad_ = std::fmod(era_rad_ + rate_rad_per_s_ * dt_s, kTwoPi);
  if (era_rad_ < 0.0) era_rad_ += kTwoPi;
  c_fi_ = w_ * rot3(era_rad_) * c2i_;
}

}  // namespace dss::astro
