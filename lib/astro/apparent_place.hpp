#pragma once
// Apparent place of catalog stars in the planet frame F_F (ITRS, or the body-fixed frame of
// another body: docs/bodies.md) as seen by an observer on the body, airless: space motion to the epoch (with the Roemer delay, as SOFA pmpx), annual
// parallax, light deflection by the Sun (SOFA ldsun), then relativistic aberration for the
// observer's barycentric velocity (Earth orbit + diurnal rotation; SOFA ab), then C_FI.
//
// prepare() does the full reduction once per epoch (O(1) per epoch, ~2 us with 2000B);
// star_f() is then a handful of flops per star. advance_to() is the fast path for nearby
// instants: Earth rotation advanced about the CIP, everything else held.
#include <cstdint>

#include "astro/body.hpp"
#include "astro/earth_ephemeris.hpp"
#include "astro/earth_orientation.hpp"
#include "astro/time_scales.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss::astro {

// A catalog star: ICRS, epoch J2000.0 (TDB).
struct StarPlace {
  double ra_rad = 0.0;
  double dec_rad = 0.0;
  double pmra_rad_per_yr = 0.0;   // mu_alpha cos(delta)
  double pmdec_rad_per_yr = 0.0;  // mu_delta
  double parallax_rad = 0.0;
};

// The same from catalog units (deg, mas/yr, mas).
StarPlace star_place_from_catalog_units(double ra_deg, double dec_deg, double pmra_mas_per_yr,
                                        double pmdec_mas_per_yr, double parallax_mas);

// Light deflection by the Sun of a unit direction p (SOFA ldsun): e = unit vector from the Sun
// to the observer, em = their distance (au).
Vec3 sun_deflection(const Vec3& p, const Vec3& e, double em_au);
// Relativistic aberration (SOFA ab): p natural direction, v_c observer's barycentric velocity
// in units of c, s_au distance Sun-observer, bm1 = sqrt(1 - |v_c|^2).
Vec3 relativistic_aberration(const Vec3& p, const Vec3& v_c, double s_au, double bm1);

struct ApparentPlaceOptions {
  NutationFn nutation = &nutation_iau2000b;
  bool diurnal_aberration = true;  // include the observer's rotation velocity
  const LeapSecondTable* leap_seconds = nullptr;  // nullptr = the built-in table
  BodyId body = BodyId::kEarth;  // off the Earth the EOP are ignored (docs/bodies.md)
};

class ApparentPlace {
 public:
  // Full reduction at UTC instant t_utc_us for an observer at geodetic (lat, lon, h) on
  // the body's reference surface (WGS 84 on the Earth) (only the diurnal aberration and the geocentric parallax use the position:
  // 1 km of error there costs < 0.01 mas). Outputs untouched on failure.
  Status prepare(std::int64_t t_utc_us, const EarthOrientationParams& eop, double approx_lat_rad,
                 double approx_lon_rad, double h_m);
  Status prepare(const UtcTime& utc, const EarthOrientationParams& eop, double approx_lat_rad,
                 double approx_lon_rad, double h_m, const ApparentPlaceOptions& options);

  // Moves the observer (the diurnal-aberration iteration) keeping the epoch.
  Status set_observer(double lat_rad, double lon_rad, double h_m);

  // Fast path: this context moved by dt_s seconds: ERA advanced about the CIP, the
  // observer's velocity turned with the Earth; precession-nutation, polar motion, the Earth's
  // orbital state and the proper-motion epoch held. Error vs the full reduction (tested):
  // <= 0.3 mas for 60 s, <= 3 mas for 10 min; C_FI alone: README, "Fast path".
  void advance(double dt_s);

  // Unit direction, in F_F, of the star as seen by the observer (airless).
  Vec3 star_f(const StarPlace& star) const;
  // The same in F_I (GCRS axes): before the rotation to F_F.
  Vec3 star_i(const StarPlace& star) const;
  // A direction in F_I (ICRS, infinitely far, no motion) through deflection and aberration.
  Vec3 direction_i(const Vec3& u_icrs) const;

  const EarthOrientation& earth_orientation() const { return eo_; }
  const Mat3& c_fi() const { return eo_.c_fi(); }
  Vec3 cip_axis_f() const { return eo_.cip_axis_f(); }
  Vec3 rotate_about_cip(const Vec3& v_f, double angle_rad) const {
    return eo_.rotate_about_cip(v_f, angle_rad);
  }

  const Body& body() const { return *body_; }
  const JulianDate& tt() const { return tt_; }
  const JulianDate& ut1() const { return ut1_; }  // off the Earth: TT (UT1 is the Earth's)
  // The body's centre (the Earth's on the Earth).
  const EarthState& earth() const { return earth_; }
  // Observer's barycentric velocity in units of c (GCRS axes), and position (au).
  const Vec3& observer_velocity_c() const { return v_c_; }
  const Vec3& observer_position_bary_au() const { return pob_au_; }

 private:
  void update_observer_terms();
  Status prepare_iau_body(const Body& b, const UtcTime& utc, const LeapSecondTable& table);
  Status prepare_earth(const UtcTime& utc, const EarthOrientationParams& eop,
                       const ApparentPlaceOptions& options, const LeapSecondTable& table);

  const Body* body_ = &kEarthBody;
  EarthOrientation eo_;
  JulianDate tt_{}, ut1_{};
  EarthState earth_{};
  bool diurnal_ = true;
  double lat_rad_ = 0.0, lon_rad_ = 0.0, h_m_ = 0.0;
  double pm_years_ = 0.0;           // TDB - J2000.0 in Julian years
  Vec3 pob_au_ = Vec3::Zero();      // observer barycentric position
  Vec3 v_c_ = Vec3::Zero();         // observer barycentric velocity / c
  double bm1_ = 1.0;                // sqrt(1 - |v|^2)
  Vec3 sun_to_obs_unit_ = Vec3::UnitX();
  double sun_obs_dist_au_ = 1.0;
};

}  // namespace dss::astro
