#pragma once
// Fixed-size numeric types shared by the whole firmware path. No type here ever allocates:
// star batches are Dynamic-row matrices with a compile-time maximum, stored inline.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products, quaternions
#include <Eigen/LU>        // determinants of fixed-size matrices
#include <cstdint>

namespace dss {

inline constexpr int kMaxStars = 64;   // stars in one solve (one frame or a pooled batch)
inline constexpr int kMaxFrames = 16;  // frames pooled into one solve

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Quat = Eigen::Quaternion<double>;

// Row i is one star's unit vector. Column-major with at most kMaxStars rows, stored inline.
using StarMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxStars, 3>;
using StarVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStars, 1>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kRadPerArcsec = kPi / (180.0 * 3600.0);
inline constexpr double kArcsecPerRad = 1.0 / kRadPerArcsec;

}  // namespace dss
