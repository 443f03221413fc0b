// `dss record-frame FILE`: one recorded frame for the firmware's replay build (dss-replay.elf):
// the ST-16RT result record the tracker would send over a simulated site (the real sky down to
// the firmware catalog's magnitude limit, apparent places, noise) and the inclinometer reading
// paired with it, in the layout of app/firmware/recorded_frame.hpp.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <random>

#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "firmware/recorded_frame.hpp"
#include "hil/real_sky.hpp"
#include "sim/synthetic_frame.hpp"
#include "tools/output_file.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

int run_record_frame(int argc, char** argv) {
  CLI::App app{"Write one recorded frame (tracker record + inclinometer reading) of a simulated site."};
  app.name("dss record-frame");
  std::string path;
  double heading_deg = 30.0, beta_deg = 1.5, gamma_deg = -0.8;
  std::int64_t t_utc_us = 0;
  int stars = 10;
  std::uint64_t seed = defaults::kSeed;
  std::string body;
  app.add_option("file", path, "output file")->required();
  SiteOptions site_options(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
  add_body_option(app, body);
  app.add_option("--heading-deg", heading_deg, "azimuth of the inclinometer x axis");
  app.add_option("--beta-deg", beta_deg, "inclinometer tilt beta")->check(CLI::Range(-45.0, 45.0));
  app.add_option("--gamma-deg", gamma_deg, "inclinometer tilt gamma")->check(CLI::Range(-45.0, 45.0));
  Epoch epoch;
  add_epoch_option(app, epoch);
  app.add_option("--t-utc-us", t_utc_us, "the same as --epoch, in us since 1970 (UTC)")
      ->excludes(epoch.option);
  app.add_option("--stars", stars, "stars in the frame (the brightest in the field)")->check(CLI::Range(3, 64));
  Noise noise;
  add_noise_options(app, noise);
  add_seed_option(app, seed);
  CLI11_PARSE(app, argc, argv);
  std::string error;
  if (!site_options.resolve(error)) {
    std::fprintf(stderr, "dss record-frame: %s\n", error.c_str());
    return 2;
  }
  if (app.count("--t-utc-us") == 0) t_utc_us = epoch.utc.t_utc_us;
  const double sigma_star_arcsec = noise.sigma_star_arcsec, sigma_incl_arcsec = noise.sigma_incl_arcsec;

  sim::SyntheticScene scene;
  scene.lat_rad = site_options.site.lat_deg * kRadPerDeg;
  scene.lon_rad = site_options.site.lon_deg * kRadPerDeg;
  scene.heading_rad = heading_deg * kRadPerDeg;
  scene.beta_rad = beta_deg * kRadPerDeg;
  scene.gamma_rad = gamma_deg * kRadPerDeg;
  const Mat3 c_fs = sim::scene_c_fs(scene);
  std::mt19937_64 rng(seed);
  hil::RealSkyConfig sky;
  sky.mag_limit = DSS_FIRMWARE_CATALOG_VMAX;
  sky.max_stars = stars;
  sky.sigma_star_rad = sigma_star_arcsec * kRadPerArcsec;
  const auto seen = hil::observe_real_sky(sky, t_utc_us, scene.lat_rad, scene.lon_rad, site_options.site.h_m, c_fs, rng);
  if (static_cast<int>(seen.size()) < stars) {
    std::fprintf(stderr, "dss record-frame: only %zu catalog stars in the field (asked for %d)\n",
                 seen.size(), stars);
    return 1;
  }
  firmware::RecordedFrame f;
  f.tracker.t_exposure_us = t_utc_us;
  f.tracker.exposure_us = 100000;
  f.tracker.n_stars = seen.size();
  for (std::size_t i = 0; i < seen.size(); ++i)
    f.tracker.stars[i] = {seen[i].id, {seen[i].v_s.x(), seen[i].v_s.y(), seen[i].v_s.z()}, seen[i].mag};
  const Vec3 g_a = (c_fs * scene.c_sa).transpose() * gravity_f_from_lat_lon(scene.lat_rad, scene.lon_rad);
  double x = 0, y = 0;
  angles_from_gravity_a(g_a, x, y);
  std::normal_distribution<double> n(0.0, sigma_incl_arcsec * kRadPerArcsec);
  f.x_deg = (x + n(rng)) * kDegPerRad;
  f.y_deg = (y + n(rng)) * kDegPerRad;
  f.temp_c = 20.0;
  std::uint8_t buf[firmware::kMaxRecordedFrame];
  const std::size_t len = firmware::write_recorded_frame(f, buf, sizeof buf);
  if (len == 0) {
    std::fprintf(stderr, "dss record-frame: the frame does not fit a recorded frame\n");
    return kExitRejected;
  }
  OutputFile out(path);
  if (!out.write(std::string(reinterpret_cast<const char*>(buf), len)) || !out.commit()) {
    std::fprintf(stderr, "dss record-frame: %s\n", out.error().c_str());
    return kExitRejected;
  }
  std::fprintf(stderr, "dss record-frame: %zu stars, %zu bytes -> %s\n", seen.size(), len, path.c_str());
  return 0;
}

}  // namespace dss::tools
