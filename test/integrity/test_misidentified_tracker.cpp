// The emulated tracker's misidentification fault (a star's id replaced by its nearest catalog
// neighbour's, as `dss hil --misidentify-rate` injects it) through the firmware's fix engine: the
// integrity test excludes such stars, and no fix is reported valid beyond its protection level
// or 5 sigma_geo.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "catalog/catalog.hpp"
#include "core/geodesy.hpp"
#include "emulators/scene.hpp"
#include "firmware/fix_engine.hpp"
#include "hil/real_sky_source.hpp"

using namespace dss;

namespace {

struct Tally {
  int frames = 0, valid = 0, with_one_fault = 0, one_fault_excluded = 0, misidentified = 0;
  double worst_error_over_pl = 0.0, worst_error_over_sigma = 0.0;
};

Tally run_frames(int n, double rate) {
  emu::SceneConfig sc;
  hil::RealSkyConfig sky;
  sky.mag_limit = static_cast<double>(catalog::magnitude_limit());
  sky.max_stars = sc.n_stars;
  const double lat = sc.lat_deg * kRadPerDeg, lon = sc.lon_deg * kRadPerDeg;
  auto source = std::make_unique<hil::RealSkySource>(sky, lat, lon, 0.0, rate);
  const hil::RealSkySource* src = source.get();
  emu::SceneModel scene(sc, std::move(source));
  firmware::FixEngine engine;
  engine.configure(protocol::Settings{});
  Tally t;
  for (int k = 0; k < n; ++k) {
    const std::int64_t t_us = sc.t0_utc_us + 500000LL * k;
    const std::uint64_t before = src->misidentified();
    const st16rt::TrackerResult tracker = scene.tracker_result(t_us);
    const int faults = static_cast<int>(src->misidentified() - before);
    const emu::TiltObservation tilt = scene.tilt_reading(t_us);
    firmware::InclinometerSample incl;
    incl.x_rad = tilt.x_deg * kRadPerDeg;
    incl.y_rad = tilt.y_deg * kRadPerDeg;
    incl.temp_c = tilt.temp_c;
    protocol::FixMessage fix;
    if (!engine.add_frame(tracker, incl, {}, fix)) continue;
    const protocol::IntegrityMessage& im = engine.last_integrity();
    ++t.frames;
    t.misidentified += faults;
    const bool valid = (fix.flags & protocol::kFixValid) != 0;
    if (faults == 1) {
      ++t.with_one_fault;
      if (valid && im.n_excluded >= 1) ++t.one_fault_excluded;
    }
    if (!valid) continue;
    ++t.valid;
    const double err = north_east_offset_m(kWgs84, lat, lon, fix.lat_rad, fix.lon_rad).norm();
    t.worst_error_over_sigma = std::fmax(t.worst_error_over_sigma, err / static_cast<double>(fix.sigma_geo_m));
    if (im.flags & protocol::kIntegrityPlAvailable)
      t.worst_error_over_pl = std::fmax(t.worst_error_over_pl, err / static_cast<double>(im.protection_level_m));
  }
  return t;
}

}  // namespace

TEST(MisidentifiedTracker, FirmwareExcludesNeighbourIdsAndStaysWithinItsProtectionLevel) {
  const Tally t = run_frames(150, 0.08);
  std::printf("misidentified stars %d in %d frames; %d frames with one: %d valid with it excluded; "
              "%d valid; worst error/PL %.2f, error/sigma_geo %.2f\n",
              t.misidentified, t.frames, t.with_one_fault, t.one_fault_excluded, t.valid,
              t.worst_error_over_pl, t.worst_error_over_sigma);
  EXPECT_EQ(t.frames, 150);
  ASSERT_GE(t.with_one_fault, 30);  // the fault is injected (8 % of 10 stars a frame)
  // The rest: a neighbour also in the field (a duplicated catalog star: the frame is refused) or
  // one displaced along azimuth, which the test cannot see and the fix does not feel.
  EXPECT_GE(t.one_fault_excluded, 0.8 * t.with_one_fault);
  EXPECT_LE(t.worst_error_over_pl, 1.0);
  EXPECT_LE(t.worst_error_over_sigma, 5.0);
}

TEST(MisidentifiedTracker, NoFaultWithoutTheRate) {
  const Tally t = run_frames(40, 0.0);
  EXPECT_EQ(t.misidentified, 0);
  EXPECT_EQ(t.valid, t.frames);
}
