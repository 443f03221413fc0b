// Identification by attitude on the host catalog: the indexed search gives exactly what the
// plain rule gives, finds perturbed catalog stars, rejects ambiguous pairs, reports no match
// off the catalog, and allocates nothing.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "catalog/catalog.hpp"
#include "catalog_test_util.hpp"
#include "counting_new.hpp"

using namespace dss;
using namespace dss::catalog;
using namespace dss::catalog::testing;

namespace {

constexpr float kNoMag = std::numeric_limits<float>::quiet_NaN();
constexpr double kTol = 60.0 * kRadPerArcsec;

const ReferenceIdentifier& reference() {
  static const ReferenceIdentifier r;
  return r;
}

void expect_same(const IdentifyResult& got, const IdentifyResult& want) {
  ASSERT_EQ(got.status, want.status);
  // An ambiguous result's entry may be either of two stars at the same distance (the source
  // lists 99 positions twice), so only its distance is compared.
  if (want.status == IdentifyStatus::kMatched) {
    ASSERT_EQ(got.entry.id, want.entry.id);
  }
  if (want.status == IdentifyStatus::kMatched || want.status == IdentifyStatus::kAmbiguous) {
    ASSERT_NEAR(got.separation_rad, want.separation_rad, 1e-12);
  }
}

}  // namespace

TEST(Identify, FindsThousandsOfPerturbedCatalogStars) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, size() - 1);
  const double sigma = kTol / 10.0;  // well below the tolerance
  int matched_right = 0, ambiguous = 0;
  constexpr int kTrials = 5000;
  for (int t = 0; t < kTrials; ++t) {
    CatalogEntry truth{};
    ASSERT_TRUE(entry_at(pick(rng), truth));
    const Vec3 s = perturb(unit_from_ra_dec(truth.ra_rad, truth.dec_rad), sigma, rng);
    // Magnitude given (as a tracker reports it, off by a few tenths) and not given.
    const float mag = truth.v_mag + 0.3f;
    const IdentifyResult with_mag = identify_by_attitude(s, mag, kTol);
    const IdentifyResult without = identify_by_attitude(s, kNoMag, kTol);
    expect_same(with_mag, reference().identify(s, mag, kTol));
    expect_same(without, reference().identify(s, kNoMag, kTol));
    if (with_mag.status == IdentifyStatus::kMatched) {
      ASSERT_EQ(with_mag.entry.id, truth.id);  // a match is never the wrong star
      ++matched_right;
    } else {
      ASSERT_EQ(with_mag.status, IdentifyStatus::kAmbiguous) << truth.id;
      ++ambiguous;
    }
    if (without.status == IdentifyStatus::kMatched) {
      ASSERT_EQ(without.entry.id, truth.id);
    }
  }
  // Stars with a neighbour within a couple of arcminutes are rejected, the rest found.
  std::printf("perturbed stars: %d matched, %d rejected as ambiguous of %d\n", matched_right, ambiguous, kTrials);
  EXPECT_GT(matched_right, kTrials * 95 / 100);
}

TEST(Identify, AgreesWithThePlainRuleAnywhereOnTheSky) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  int matches = 0;
  for (int t = 0; t < 3000; ++t) {
    const Vec3 s(n(rng), n(rng), n(rng));
    // Large tolerances too, so that searches span bands, the RA wrap and the poles.
    const double tol = (t % 3 == 0) ? 0.5 * kRadPerDeg : (t % 3 == 1 ? 0.05 * kRadPerDeg : kTol);
    const IdentifyResult got = identify_by_attitude(s, kNoMag, tol);
    expect_same(got, reference().identify(s, kNoMag, tol));
    matches += got.status == IdentifyStatus::kMatched ? 1 : 0;
  }
  EXPECT_GT(matches, 10);
}

TEST(Identify, HandlesThePolesAndTheRaWrap) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ra(0.0, kTwoPi), small(-0.02, 0.02);
  for (int t = 0; t < 200; ++t) {
    // Near the celestial poles and across RA = 0.
    const double dec = (t % 2 == 0 ? 1 : -1) * (kPi / 2 - std::fabs(small(rng)));
    const Vec3 pole = unit_from_ra_dec(ra(rng), dec);
    const Vec3 wrap = unit_from_ra_dec(small(rng), small(rng) * 40.0);
    for (const Vec3& s : {pole, wrap}) {
      for (double tol : {kTol, 0.3 * kRadPerDeg, 2.0 * kRadPerDeg}) {
        expect_same(identify_by_attitude(s, kNoMag, tol), reference().identify(s, kNoMag, tol));
      }
    }
  }
  // Polaris, 0.74° from the pole, from a direction 20" away.
  std::mt19937_64 r2(1);
  CatalogEntry polaris{};
  ASSERT_TRUE(find_by_id(make_id(17926, 3795, 0), polaris));
  ASSERT_NEAR(polaris.v_mag, 1.97f, 1e-4f);
  const Vec3 s = perturb(unit_from_ra_dec(polaris.ra_rad, polaris.dec_rad), 20.0 * kRadPerArcsec, r2);
  const IdentifyResult res = identify_by_attitude(s, 2.1f, kTol);
  ASSERT_EQ(res.status, IdentifyStatus::kMatched);
  EXPECT_EQ(res.entry.id, polaris.id);
}

TEST(Identify, RejectsAmbiguousPairsAndLetsMagnitudeDecide) {
  const ReferenceIdentifier& ref = reference();
  int pairs = 0, decided = 0;
  for (std::size_t i = 0; i < ref.count() && pairs < 50; i += 7) {
    std::size_t j = 0;
    const double d = ref.nearest_other_rad(i, &j);
    if (!(d > 5.0 * kRadPerArcsec && d < 0.5 * kTol)) continue;
    const Vec3 mid = (ref.dir(i) + ref.dir(j)).normalized();
    // Both within the tolerance of the midpoint: ambiguous without a magnitude.
    const IdentifyResult r = identify_by_attitude(mid, kNoMag, kTol);
    ASSERT_EQ(r.status, IdentifyStatus::kAmbiguous) << ref.entry(i).id;
    ++pairs;
    // A magnitude that fits one star only decides it.
    const float mi = ref.entry(i).v_mag, mj = ref.entry(j).v_mag;
    if (std::fabs(mi - mj) > 2.5f) {
      const IdentifyResult m = identify_by_attitude(mid, mi, kTol);
      ASSERT_EQ(m.status, IdentifyStatus::kMatched);
      EXPECT_EQ(m.entry.id, ref.entry(i).id);
      ++decided;
    }
  }
  EXPECT_EQ(pairs, 50);
  EXPECT_GT(decided, 0);
}

TEST(Identify, RatioTestRejectsARunnerUpJustOutsideTheTolerance) {
  const ReferenceIdentifier& ref = reference();
  int checked = 0;
  for (std::size_t i = 0; i < ref.count() && checked < 20; i += 5) {
    std::size_t j = 0;
    const double d = ref.nearest_other_rad(i, &j);
    if (!(d > 1.2 * kTol && d < 1.8 * kTol)) continue;
    // 0.4 d from star i toward star j: i at 0.4 d (inside), j at 0.6 d (beyond) -> ratio 1.5 < 2.
    const Vec3 toward = (ref.dir(j) - ref.dir(i)).normalized();
    const Vec3 s = (ref.dir(i) + 0.4 * d * toward).normalized();
    if (ref.identify(s, kNoMag, 0.5 * d).status != IdentifyStatus::kAmbiguous) continue;  // a third star
    IdentifyOptions no_ratio;
    no_ratio.min_distance_ratio = 1.0;
    EXPECT_EQ(identify_by_attitude(s, kNoMag, 0.5 * d).status, IdentifyStatus::kAmbiguous);
    const IdentifyResult r = identify_by_attitude(s, kNoMag, 0.5 * d, no_ratio);
    EXPECT_EQ(r.status, IdentifyStatus::kMatched);
    EXPECT_EQ(r.entry.id, ref.entry(i).id);
    ++checked;
  }
  EXPECT_EQ(checked, 20);
}

TEST(Identify, ReportsNoMatchOffTheCatalog) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> n(0.0, 1.0);
  int empty = 0;
  for (int t = 0; t < 2000 && empty < 500; ++t) {
    const Vec3 s = Vec3(n(rng), n(rng), n(rng)).normalized();
    if (reference().identify(s, kNoMag, 2.0 * kTol).status != IdentifyStatus::kNoMatch) continue;
    const IdentifyResult r = identify_by_attitude(s, kNoMag, kTol);
    ASSERT_EQ(r.status, IdentifyStatus::kNoMatch);
    EXPECT_TRUE(std::isnan(r.separation_rad));
    ++empty;
  }
  EXPECT_EQ(empty, 500);
}

TEST(Identify, MagnitudeMismatchIsItsOwnStatus) {
  CatalogEntry sirius{};
  ASSERT_TRUE(find_by_id(make_id(7328, 10128, 0), sirius));
  const Vec3 s = unit_from_ra_dec(sirius.ra_rad, sirius.dec_rad);
  EXPECT_EQ(identify_by_attitude(s, -1.0f, kTol).status, IdentifyStatus::kMatched);
  EXPECT_EQ(identify_by_attitude(s, 4.0f, kTol).status, IdentifyStatus::kMagnitudeMismatch);
  IdentifyOptions wide;
  wide.mag_tolerance = 6.0f;
  EXPECT_EQ(identify_by_attitude(s, 4.0f, kTol, wide).status, IdentifyStatus::kMatched);
}

TEST(Identify, ProperMotionToTheEpochWhenAsked) {
  // The fastest star of the table moves several arcminutes in 25 years.
  CatalogEntry fast{};
  double best = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{};
    ASSERT_TRUE(entry_at(i, e));
    const double pm = std::hypot(e.pmra_rad_per_yr, e.pmdec_rad_per_yr);
    if (pm > best) {
      best = pm;
      fast = e;
    }
  }
  ASSERT_GT(best * kMasPerRad, 5000.0);
  const double years = 25.0;
  const double dec = fast.dec_rad + fast.pmdec_rad_per_yr * years;
  const double ra = fast.ra_rad + fast.pmra_rad_per_yr * years / std::cos(fast.dec_rad);
  const Vec3 s = unit_from_ra_dec(ra, dec);
  const double tol = 30.0 * kRadPerArcsec;
  EXPECT_EQ(identify_by_attitude(s, fast.v_mag, tol).status, IdentifyStatus::kNoMatch);
  IdentifyOptions at_epoch;
  at_epoch.years_since_j2000 = years;
  const IdentifyResult r = identify_by_attitude(s, fast.v_mag, tol, at_epoch);
  ASSERT_EQ(r.status, IdentifyStatus::kMatched);
  EXPECT_EQ(r.entry.id, fast.id);
  EXPECT_LT(r.separation_rad, 1.0 * kRadPerArcsec);
}

TEST(Identify, InvalidInputsAreReportedNotSearched) {
  const Vec3 x = Vec3::UnitX();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(identify_by_attitude(Vec3::Zero(), kNoMag, kTol).status, IdentifyStatus::kInvalidInput);
  EXPECT_EQ(identify_by_attitude(Vec3(nan, 0, 1), kNoMag, kTol).status, IdentifyStatus::kInvalidInput);
  EXPECT_EQ(identify_by_attitude(x, kNoMag, 0.0).status, IdentifyStatus::kInvalidInput);
  EXPECT_EQ(identify_by_attitude(x, kNoMag, -1.0).status, IdentifyStatus::kInvalidInput);
  EXPECT_EQ(identify_by_attitude(x, kNoMag, nan).status, IdentifyStatus::kInvalidInput);
  EXPECT_EQ(identify_by_attitude(x, std::numeric_limits<float>::infinity(), kTol).status,
            IdentifyStatus::kInvalidInput);
  // A non-unit direction is fine: only its direction counts.
  CatalogEntry vega{};
  ASSERT_TRUE(find_by_id(make_id(12878, 27923, 0), vega));
  const IdentifyResult r = identify_by_attitude(7.5 * unit_from_ra_dec(vega.ra_rad, vega.dec_rad), 0.0f, kTol);
  ASSERT_EQ(r.status, IdentifyStatus::kMatched);
  EXPECT_EQ(r.entry.id, vega.id);
}

TEST(Identify, StatusesAreCountable) {
  int counters[kIdentifyStatusCount] = {};
  for (IdentifyStatus s : {IdentifyStatus::kMatched, IdentifyStatus::kNoMatch, IdentifyStatus::kAmbiguous,
                           IdentifyStatus::kMagnitudeMismatch, IdentifyStatus::kInvalidInput}) {
    const int i = static_cast<int>(s);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, kIdentifyStatusCount);
    ++counters[i];
    EXPECT_STRNE(to_string(s), "unknown");
  }
  for (int c : counters) EXPECT_EQ(c, 1);
}

TEST(Identify, LookupAndIdentificationAllocateNothing) {
  (void)reference();
  std::mt19937_64 rng(15);
  std::normal_distribution<double> n(0.0, 1.0);
  const long before = dss::test::operator_new_calls();
  int found = 0;
  for (int t = 0; t < 200; ++t) {
    const IdentifyResult r = identify_by_attitude(Vec3(n(rng), n(rng), n(rng)), kNoMag, 0.3 * kRadPerDeg);
    CatalogEntry e{};
    found += find_by_id(r.entry.id, e) ? 1 : 0;
  }
  EXPECT_EQ(dss::test::operator_new_calls(), before);
  EXPECT_GT(found, 0);
}
