// The astronomy allocates nothing: the full reduction, the fast path, apparent places and
// refraction run with Eigen's allocation forbidden and a counting operator new.
#include <gtest/gtest.h>


#include "astro/apparent_place.hpp"
#include "astro/leap_seconds_list.hpp"
#include "astro/refraction.hpp"
#include "counting_new.hpp"

using namespace dss;
using namespace dss::astro;

TEST(AstroNoHeap, ReductionApparentPlaceAndRefractionAllocateNothing) {
  const long before = dss::test::operator_new_calls();
  Eigen::internal::set_is_malloc_allowed(false);
  ApparentPlace ap;
  const Status a = ap.prepare(1622520720250000LL, EarthOrientationParams{0.1, 1e-6, 2e-6, 0, 0},
                              0.7, -1.3, 100.0);
  ap.advance(0.5);
  const Vec3 s = ap.star_f(StarPlace{1.0, 0.5, 1e-7, 1e-7, 1e-8});
  const Refraction r(Atmosphere{1000.0, 10.0, 0.5, 0.55, RefractionModel::kRefco});
  const Vec3 t = r.remove(r.add(s, Vec3::UnitZ()), Vec3::UnitZ());
  LeapSecondTable table;
  const LeapSecondsParseResult p = parse_leap_seconds_list("2272060800 10\n2287785600 11\n", table);
  UtcTime later;
  const Status b = utc_plus_seconds(UtcTime{1622520720250000LL, false}, 12.5, later);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(dss::test::operator_new_calls(), before);
  EXPECT_EQ(a, Status::kOk);
  EXPECT_EQ(b, Status::kOk);
  EXPECT_EQ(p.status, Status::kOk);
  EXPECT_NEAR(s.norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.norm(), 1.0, 1e-12);
}
