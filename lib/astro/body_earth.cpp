// The Earth: WGS 84, the CIO-based orientation with EOP (astro/earth_orientation.hpp) and the
// compact ephemeris of astro/earth_ephemeris.hpp.
#include "astro/body.hpp"
#include "astro/earth_orientation.hpp"

namespace dss::astro {

constinit const Body kEarthBody{BodyId::kEarth, "earth", kWgs84, kEraRateRadPerS, AtmosphereKind::kAir,
                      false, nullptr, &earth_state};

}  // namespace dss::astro
