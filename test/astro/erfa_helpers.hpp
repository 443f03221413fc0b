#pragma once
// Test-only bridges to ERFA (the reference the astronomy is checked against).
#include <erfa.h>
#include <erfam.h>

#include <cmath>
#include <cstdint>

#include "astro/time_scales.hpp"
#include "core/types.hpp"

namespace dss::test {

// ERFA's quasi-JD UTC for a POSIX time (never inside a leap second).
inline void erfa_utc_from_posix_us(std::int64_t t_utc_us, double& utc1, double& utc2) {
  const std::int64_t day = (t_utc_us >= 0 ? t_utc_us : t_utc_us - 86400000000LL + 1) / 86400000000LL;
  const std::int64_t rem_us = t_utc_us - day * 86400000000LL;
  int iy, im, id;
  double fd;
  eraJd2cal(2440587.5 + static_cast<double>(day), 0.0, &iy, &im, &id, &fd);
  const double sec_of_day = static_cast<double>(rem_us) * 1e-6;
  const int hr = static_cast<int>(sec_of_day / 3600.0);
  const int mn = static_cast<int>((sec_of_day - hr * 3600.0) / 60.0);
  const double sec = sec_of_day - hr * 3600.0 - mn * 60.0;
  eraDtf2d("UTC", iy, im, id, hr, mn, sec, &utc1, &utc2);
}

inline Mat3 to_mat(const double r[3][3]) {
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[i][j];
  return m;
}

// Angle between two unit vectors (stable).
inline double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Largest rotation angle of A B^T (how far two rotation matrices differ).
inline double rotation_difference_rad(const Mat3& a, const Mat3& b) {
  const Mat3 d = a * b.transpose();
  const double s = 0.5 * Vec3(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1)).norm();
  const double c = 0.5 * (d.trace() - 1.0);
  return std::atan2(s, c);
}

// Local unit vector in F_F (ITRS) from azimuth (from north toward east) and zenith distance at
// geodetic (lat, lon).
inline Vec3 itrs_from_az_zd(double az, double zd, double lat, double lon) {
  const double sl = std::sin(lon), cl = std::cos(lon), sp = std::sin(lat), cp = std::cos(lat);
  const Vec3 north(-sp * cl, -sp * sl, cp), east(-sl, cl, 0.0), up(cp * cl, cp * sl, sp);
  return std::sin(zd) * (std::cos(az) * north + std::sin(az) * east) + std::cos(zd) * up;
}

}  // namespace dss::test
