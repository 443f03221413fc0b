// `dss demo`: the core end to end on a simulated sky. Each frame: a random heading and tilt at
// one random site, stars inside the tracker's field, the sensors' noise; then solve, covariance
// and the fix line, with its error against the truth. A summary goes to stderr.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "host/fix_record.hpp"
#include "sim/synthetic_frame.hpp"
#include "tools/output_file.hpp"
#include "tools/progress_bar.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"
#include "tools/work_budget.hpp"

namespace dss::tools {

int run_demo(int argc, char** argv) {
  CLI::App app{"Solve simulated frames at a random site; print fix lines and their error."};
  app.name("dss demo");
  int frames = 20, stars = 10;
  std::uint64_t seed = defaults::kSeed;
  Noise noise_opt;
  std::string body;
  double tilt_sigma_deg = 2.0;
  bool unit_norm = false;
  app.add_option("--frames", frames, "frames to simulate")->check(CLI::Range(1, 1000000));
  app.add_option("--stars", stars, "stars per frame")->check(CLI::Range(3, kMaxStars));
  add_seed_option(app, seed);
  add_noise_options(app, noise_opt);
  add_body_option(app, body);
  app.add_option("--tilt-sigma-deg", tilt_sigma_deg, "boresight tilt from zenith, 1 sigma")
      ->check(CLI::Range(0.0, 20.0));
  app.add_flag("--unit-norm", unit_norm, "use the exact unit-norm (Lagrange) solve");
  bool force = false;
  app.add_flag("--force", force, "run even when the estimated work is above the limit (600 s)");
  app.get_formatter()->column_width(30);
  CLI11_PARSE(app, argc, argv);
  // Measured: 20 000 frames of 64 stars in 0.65 s, fix lines included (1 us a star, rounded up).
  if (!work_allowed("dss demo", {1.0 * frames, "frames", 1e-6 * frames * stars, 0.0}, force))
    return kExitUsage;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  sim::SyntheticScene scene;
  scene.lat_rad = std::asin(2.0 * u01(rng) - 1.0) * 0.95;
  scene.lon_rad = (2.0 * u01(rng) - 1.0) * kPi;
  scene.sigma_star_rad = noise_opt.sigma_star_arcsec * kRadPerArcsec;
  scene.sigma_incl_rad = noise_opt.sigma_incl_arcsec * kRadPerArcsec;
  const NoiseModel noise{scene.sigma_star_rad, scene.sigma_incl_rad};
  std::fprintf(stderr, "dss demo: site lat %.6f deg, lon %.6f deg; %d frames of %d stars\n",
               scene.lat_rad * kDegPerRad, scene.lon_rad * kDegPerRad, frames, stars);

  StarBatch batch;
  double sum_err2 = 0.0, sum_sigma2 = 0.0;
  int n_ok = 0;
  ProgressBar bar("dss demo");
  for (int f = 0; f < frames; ++f) {
    if ((f & 255) == 0) bar.update(f, frames);
    scene.heading_rad = 2.0 * kPi * u01(rng);
    scene.beta_rad = tilt_sigma_deg * kRadPerDeg * n01(rng);
    scene.gamma_rad = tilt_sigma_deg * kRadPerDeg * n01(rng);
    sim::make_synthetic_batch(scene, stars, rng, batch);
    GravitySolution sol;
    const Status st = unit_norm ? solve_gravity_unit_norm(batch, SolveOptions{}, sol)
                                : solve_gravity(batch, SolveOptions{}, sol);
    host::FixRecord rec;
    rec.n_frames = 1;
    FixCovariance cov;
    if (st == Status::kOk && fix_covariance(batch, sol, noise, kWgs84, cov) == Status::kOk) {
      const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
      rec.valid = true;
      rec.lat_deg = ll.lat_rad * kDegPerRad;
      rec.lon_deg = ll.lon_rad * kDegPerRad;
      rec.sigma_geo_m = cov.sigma_geo_m;
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) rec.cov_north_east_m2[r][c] = cov.cov_north_east_m2(r, c);
      rec.n_stars = batch.n_stars;
      rec.rms_residual_arcsec = rms_residual_rad(batch, sol.g_f) * kArcsecPerRad;
      const Vec2 ne = north_east_offset_m(kWgs84, scene.lat_rad, scene.lon_rad, ll.lat_rad,
                                          ll.lon_rad);
      auto j = host::to_json(rec);
      j["error_m"] = ne.norm();
      std::printf("%s\n", j.dump().c_str());
      sum_err2 += ne.squaredNorm();
      sum_sigma2 += cov.sigma_geo_m * cov.sigma_geo_m;
      ++n_ok;
    } else {
      rec.error = to_string(st);
      std::printf("%s\n", host::to_json_line(rec).c_str());
    }
  }
  bar.update(frames, frames);
  if (n_ok > 0) {
    std::fprintf(stderr,
                 "dss demo: %d/%d fixes; RMS error %.1f m, RMS predicted sigma_geo %.1f m\n",
                 n_ok, frames, std::sqrt(sum_err2 / n_ok), std::sqrt(sum_sigma2 / n_ok));
  }
  return finish_stdout("dss demo", n_ok == frames ? kExitOk : kExitRejected);
}

}  // namespace dss::tools
