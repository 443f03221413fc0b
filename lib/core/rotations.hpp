#pragma once
// Passive elementary rotations (they map vector components from the old frame into the new),
// the skew matrix and the rotation-vector map C(r) = exp(-[r]x) of docs/conventions.md.
#include <cmath>

#include "core/types.hpp"

namespace dss {

// R1(a): passive rotation about x.
inline Mat3 rot1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}

// R2(a): passive rotation about y.
inline Mat3 rot2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}

// R3(a): passive rotation about z.
inline Mat3 rot3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

// [v]x such that skew(a) * b = a x b.
inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// C(r) = exp(-[r]x) exactly (Rodrigues), ≈ I - [r]x for small r (eq. 53).
inline Mat3 rotation_from_vector(const Vec3& r) {
  const double angle = r.norm();
  const Mat3 k = skew(r);
  if (angle < 1e-8) {
    // Series to second order: exact to < 1e-24 at this size.
    return Mat3::Identity() - k + 0.5 * k * k;
  }
  const double a = std::sin(angle) / angle;
  const double b = (1.0 - std::cos(angle)) / (angle * angle);
  return Mat3::Identity() - a * k + b * k * k;
}

}  // namespace dss
