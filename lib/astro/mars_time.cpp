#include "astro/mars_time.hpp"

#include <cmath>

#include "core/types.hpp"

namespace dss::astro {

namespace {
// Allison & McEwen (2000) eq. 32 with the Mars24 constants: MSD = (JD_TT - 2451549.5) / 1.0274912517
// + 44796.0 - 0.0009626.
constexpr double kMsdEpochJdTt = 2451549.5;
constexpr double kSolInDays = 1.0274912517;
constexpr double kMsdAtEpoch = 44796.0 - 0.0009626;

double hours_in_day(double h) {
  const double r = std::fmod(h, 24.0);
  return r < 0.0 ? r + 24.0 : r;
}
}  // namespace

MarsTime mars_time(const JulianDate& tt, double lon_east_rad) {
  MarsTime m;
  const double days = (tt.jd1 - kMsdEpochJdTt) + tt.jd2;
  m.msd = days / kSolInDays + kMsdAtEpoch;
  m.mtc_h = hours_in_day(24.0 * (m.msd - std::floor(m.msd)));
  m.lmst_h = hours_in_day(m.mtc_h + lon_east_rad * kDegPerRad / 15.0);
  return m;
}

}  // namespace dss::astro
