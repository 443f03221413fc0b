#pragma once
// Earth orientation C_FI (GCRS -> ITRS) by the IAU 2006/2000 CIO-based reduction:
//   C_FI = W(xp, yp, s') R3(ERA) Q(X, Y, s),
// with X, Y of the CIP from the IAU 2006 precession (Fukushima-Williams angles) and the
// IAU 2000 nutation (2000B by default; 2000A on the host by linking dss_astro_iau2000a and
// passing nutation_iau2000a), plus the IERS offsets dX, dY; s from the IAU 2006 series;
// s' = -47 uas T; polar motion xp, yp.
//
// The fast path (docs/conventions.md, paper eq. 54 done right): hold Q and W, advance the Earth
// Rotation Angle. In F_F this is a rotation about the CIP axis W e_z, not about ITRS z.
#include "astro/time_scales.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss::astro {

// Earth orientation parameters (IERS Bulletin A/B). The configuration's "eop" maps here:
// dut1_s as is, xp/yp arcsec -> rad, dx/dy mas -> rad.
struct EarthOrientationParams {
  double dut1_s = 0.0;  // UT1 - UTC
  double xp_rad = 0.0;  // polar motion
  double yp_rad = 0.0;
  double dx_rad = 0.0;  // CIP offsets dX, dY w.r.t. IAU 2006/2000A
  double dy_rad = 0.0;
};

// Rate of the Earth Rotation Angle per second of UT1.
inline constexpr double kEraRateRadPerS = kTwoPi * 1.00273781191135448 / kSecondsPerDay;

// Nutation in longitude and obliquity (rad) at TT, IAU 2000 (no IAU 2006 adjustment here).
using NutationFn = void (*)(const JulianDate& tt, double& dpsi_rad, double& deps_rad);
// IAU 2000B: 77 luni-solar terms and fixed planetary offsets (~1 mas vs 2000A). Firmware.
void nutation_iau2000b(const JulianDate& tt, double& dpsi_rad, double& deps_rad);
// IAU 2000A: 678 luni-solar + 687 planetary terms. Host only (dss_astro_iau2000a): the table
// is ~50 KB and is kept out of the firmware image.
void nutation_iau2000a(const JulianDate& tt, double& dpsi_rad, double& deps_rad);

// Earth Rotation Angle (IAU 2000) at UT1, in [0, 2 pi).
double earth_rotation_angle(const JulianDate& ut1);
// TIO locator s' (rad) at TT.
double tio_locator_s_prime(const JulianDate& tt);
// CIO locator s (rad) at TT given the CIP X, Y (IAU 2006 series).
double cio_locator_s(const JulianDate& tt, double x, double y);
// Mean obliquity of the ecliptic, IAU 2006 (rad).
double mean_obliquity_iau2006(const JulianDate& tt);

// Bias-precession-nutation matrix (GCRS -> true equator and equinox of date), IAU 2006 with
// the given IAU 2000 nutation (IAU 2006 adjustments applied to it).
Mat3 bias_precession_nutation(const JulianDate& tt, NutationFn nutation = &nutation_iau2000b);

struct CipCoordinates {
  double x = 0.0;  // rad, dX included
  double y = 0.0;  // rad, dY included
  double s = 0.0;  // CIO locator
};
CipCoordinates cip_coordinates(const JulianDate& tt, double dx_rad, double dy_rad,
                               NutationFn nutation = &nutation_iau2000b);

// Q^T of the IERS Conventions: GCRS -> CIRS from X, Y, s.
Mat3 c2i_from_xys(double x, double y, double s);
// W: TIRS -> ITRS (polar motion and s').
Mat3 polar_motion_matrix(double xp_rad, double yp_rad, double s_prime_rad);

// C_FI at one epoch, with what the fast path needs held.
class EarthOrientation {
 public:
  // Full reduction at (TT, UT1). Fails on non-finite input (then nothing changes).
  Status compute(const JulianDate& tt, const JulianDate& ut1, const EarthOrientationParams& eop,
                 NutationFn nutation = &nutation_iau2000b);
  // Another body's IAU rotation (astro/body.hpp) in the same shape: C_FI = R3(W) N with
  // N = R1(90 deg - delta0) R3(90 deg + alpha0) in place of Q and no polar motion; the fast
  // path then turns W at rate_rad_per_s about the body's pole (F_F z).
  void set_iau_rotation(const Mat3& node_matrix, double w_rad, double rate_rad_per_s);

  // GCRS -> ITRS.
  const Mat3& c_fi() const { return c_fi_; }
  // GCRS -> CIRS (precession-nutation, held by the fast path).
  const Mat3& c2i() const { return c2i_; }
  // TIRS -> ITRS (polar motion, held by the fast path).
  const Mat3& polar_motion() const { return w_; }
  double era_rad() const { return era_rad_; }
  // The rotation angle's rate (rad per SI second): the ERA's, or the body's dW/dt.
  double rotation_rate_rad_per_s() const { return rate_rad_per_s_; }
  const CipCoordinates& cip() const { return cip_; }

  // Unit CIP axis in F_F (ITRS): the axis the fast path turns about.
  Vec3 cip_axis_f() const { return w_.col(2); }

  // Rotates an F_F vector about the CIP by `angle_rad` of Earth rotation: a direction fixed in
  // F_I, seen in F_F at this epoch as v_f, is seen at this epoch + dt as
  // rotate_about_cip(v_f, kEraRateRadPerS * dt).
  Vec3 rotate_about_cip(const Vec3& v_f, double angle_rad) const;
  // The same rotation as a matrix: W R3(angle) W^T.
  Mat3 cip_rotation(double angle_rad) const;

  // Fast path: C_FI at this epoch + dt_s (SI seconds ~ UT1 seconds), Q and W held.
  Mat3 c_fi_advanced(double dt_s) const;
  // Moves this object forward by dt_s on the fast path (ERA only).
  void advance(double dt_s);

 private:
  Mat3 c_fi_ = Mat3::Identity();
  Mat3 c2i_ = Mat3::Identity();
  Mat3 w_ = Mat3::Identity();
  CipCoordinates cip_{};
  double era_rad_ = 0.0;
  double rate_rad_per_s_ = kEraRateRadPerS;
};

}  // namespace dss::astro
