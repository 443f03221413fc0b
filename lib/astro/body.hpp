#pragma once
// The body the sextant stands on (docs/bodies.md): data plus a few functions behind one
// interface, allocation-free. Earth keeps its CIO-based orientation with EOP; every other body
// is an IAU/WGCCRE rotation model, C_FI = R3(W) R1(90 deg - delta0) R3(90 deg + alpha0) at TDB,
// and a compact barycentric ephemeris. A new body is one more file defining a `Body` and one
// line in the registry (body.cpp).
#include <cstdint>
#include <string_view>

#include "astro/earth_ephemeris.hpp"
#include "astro/time_scales.hpp"
#include "core/geodesy.hpp"
#include "core/types.hpp"

namespace dss::astro {

enum class BodyId : std::uint8_t { kEarth = 0, kMars = 1, kMoon = 2 };
inline constexpr int kBodyCount = 3;

// IAU rotation elements: the north pole's right ascension alpha0 and declination delta0 (ICRS)
// and the prime meridian angle W, all in radians.
struct PoleAngles {
  double ra_rad = 0.0;
  double dec_rad = 0.0;
  double w_rad = 0.0;
};

// The body's centre in the BCRS (ICRS axes): the same three vectors as the Earth's.
using BodyState = EarthState;

// What the body's air does to starlight.
enum class AtmosphereKind : std::uint8_t {
  kAir,            // Earth: refco or Bennett (astro/refraction.hpp)
  kCarbonDioxide,  // Mars: the CO2 model of docs/bodies.md
  kNone,           // airless: a nonzero pressure is a configuration error
};

struct Body {
  BodyId id;
  const char* name;                  // as in the configuration's "body"
  Ellipsoid surface;                 // reference surface (a sphere has f = 0)
  double rotation_rate_rad_per_s;    // dW/dt (the Earth: the ERA rate)
  AtmosphereKind atmosphere;
  bool planetocentric_latitude;      // fixes report the observer's planetocentric latitude
  // The IAU rotation elements at TDB; nullptr for the Earth (CIO-based, with EOP).
  PoleAngles (*pole)(const JulianDate& tdb);
  // The body's centre at TDB.
  BodyState (*state)(const JulianDate& tdb);
};

extern const Body kEarthBody;
extern const Body kMarsBody;
extern const Body kMoonBody;

// The registry: every BodyId has a body (an out-of-range id gives the Earth).
const Body& body(BodyId id);
// "earth", "mars", "moon" -> id; false for anything else.
bool body_from_name(std::string_view name, BodyId& id);
bool body_id_valid(std::uint8_t raw);

// C_FI (ICRS -> body-fixed) of the IAU angles: R3(W) * pole_node_matrix.
Mat3 pole_node_matrix(const PoleAngles& p);  // R1(90 deg - delta0) R3(90 deg + alpha0)
Mat3 c_fi_from_pole(const PoleAngles& p);

// TDB of a UTC instant (UTC -> TT -> TDB).
Status utc_to_tdb(const UtcTime& utc, JulianDate& tdb,
                  const LeapSecondTable& table = LeapSecondTable::builtin());

// Latitudes on the reference surface. Planetographic = the angle of the ellipsoid normal (the
// geodetic latitude); planetocentric = the angle of the observer's own position vector at
// height h_m above the surface (docs/bodies.md). Equal on a sphere.
double planetocentric_from_planetographic_rad(const Ellipsoid& e, double lat_graphic_rad,
                                              double h_m);
double planetographic_from_planetocentric_rad(const Ellipsoid& e, double lat_centric_rad,
                                              double h_m);

}  // namespace dss::astro
