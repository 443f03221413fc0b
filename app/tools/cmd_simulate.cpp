// `dss simulate`: an observation log (docs/file-formats.md, JSON Lines) and its truth file for a site,
// a time span, a frame rate and an orientation plan, from the built-in catalog through the
// tracker's pinhole camera, with the sensors' noise, optional refraction, calibration errors
// and inclinometer temperature drift. The calibration (from --config, or drawn with
// --random-calibration) is applied in the inverse direction: a firmware configured with it
// recovers the site. The truth file is {"lat_deg", "lon_deg", "h_m", "calibration"}.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "host/config.hpp"
#include "host/observation_log.hpp"
#include "hil/real_sky.hpp"
#include "host/simulated_log.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/orientation_plan.hpp"
#include "sim/random.hpp"
#include "sim/scene_simulator.hpp"
#include "tools/body_options.hpp"
#include "tools/deflection_source.hpp"
#include "tools/output_file.hpp"
#include "tools/progress_bar.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"
#include "tools/work_budget.hpp"

namespace dss::tools {

namespace {

using nlohmann::ordered_json;

// A plausible set of Table 1 errors for tests of the calibration: mounting misalignments of a
// few hundredths of a degree, a timing offset of a fraction of a second, a latitude bias of
// arcseconds, scale factors within 0.5 % and small temperature coefficients.
sim::SextantCalibration random_calibration(std::uint64_t seed) {
  sim::Xoshiro256pp rng(seed ^ 0xC0FFEEull);
  const sim::NormalZiggurat& n = sim::standard_normal();
  sim::SextantCalibration c;
  const double r_sigma = 0.05 * kRadPerDeg;
  c.incl.r_x_rad = Vec3(n(rng), n(rng), n(rng)) * r_sigma;
  c.incl.r_y_rad = Vec3(n(rng), n(rng), n(rng)) * r_sigma;
  for (int k = 0; k < 2; ++k) {
    c.incl.scale[k] = 1.0 + 0.005 * n(rng);
    c.incl.k_scale_per_c[k] = 1e-4 * n(rng);
    c.incl.k_zero_rad_per_c[k] = 0.4 * kRadPerArcsec * n(rng);
  }
  c.incl.t_cal_c = 20.0;
  c.dt_s = 0.5 * n(rng);
  c.dphi_rad = 10.0 * kRadPerArcsec * n(rng);
  return c;
}

// Both outputs through temporaries: neither is replaced unless both were written whole.
bool write_outputs(const std::string& log_path, const std::string& log,
                   const std::string& truth_path, const std::string& truth) {
  OutputFile log_file(log_path), truth_file(truth_path);
  if (log_file.write(log) && truth_file.write(truth) && log_file.commit() && truth_file.commit())
    return true;
  std::fprintf(stderr, "dss simulate: %s\n",
               (!log_file.ok() ? log_file.error() : truth_file.error()).c_str());
  return false;
}

// Names each star, with probability `rate`, as its nearest catalog neighbour (the measured
// vector stays that of the star seen); returns how many.
long misidentify_stars(sim::SimulatedFrame& f, double rate, double mag_limit, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  long n = 0;
  for (sim::SimulatedStar& s : f.stars) {
    if (u01(rng) >= rate) continue;
    catalog::CatalogEntry e;
    const std::uint32_t other = hil::nearest_other_star(s.id, mag_limit, hil::kMaxNeighbourRad);
    if (other == 0 || !catalog::find_by_id(other, e)) continue;
    s = sim::simulated_star(e, s.v_s);
    ++n;
  }
  return n;
}

}  // namespace

int run_simulate(int argc, char** argv) {
  CLI::App app{"Simulate an observation log (docs/file-formats.md) and its truth file for a site, time "
               "span, frame rate and orientation plan."};
  app.name("dss simulate");
  std::string log_path, truth_path, config_path, plan_name = "random", body;
  double duration_s = 60.0, rate_hz = 2.0;
  int orientations = 10, max_stars = 10;
  double tilt_sigma_deg = 2.0, tilt_deg = 0.0, jitter_deg = 0.0, mag_limit = 9.0;
  std::vector<double> headings_deg{0.0, 90.0, 180.0, 270.0};
  std::optional<double> pressure_hpa;
  double air_temp_c = 10.0, rh = 0.0, wavelength_um = 0.55;
  std::string refraction_model = "refco";
  double temp_c = 20.0, temp_drift_c_per_h = 0.0;
  bool random_cal = false, ids_only = false;
  std::uint64_t seed = defaults::kSeed;
  sim::PinholeCamera camera;
  double pixel_um = camera.pixel_pitch_m * 1e6, focal_mm = camera.focal_length_m * 1e3;

  app.add_option("--log", log_path, "observation log to write (JSON Lines)")->required();
  app.add_option("--truth", truth_path, "truth file to write (JSON)")->required();
  app.add_option("--config", config_path,
                 "configuration (docs/file-formats.md) the simulated sextant is to be correct for: its "
                 "c_sa, calibration, eop, atmosphere and noise are used (its noise unless "
                 "--sigma-star-arcsec / --sigma-incl-arcsec are given)");
  SiteOptions site_options(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
  auto* body_opt = add_body_option(app, body, kBodiesWithModels);
  Epoch epoch;
  add_epoch_option(app, epoch, "--start");
  app.add_option("--duration-s", duration_s, "time span of the log")->check(CLI::Range(0.0, 1e7));
  app.add_option("--rate-hz", rate_hz, "frame rate")->check(CLI::Range(1e-4, 1000.0));
  app.add_option("--plan", plan_name,
                 "orientation plan: random (heading uniform, tilts N(0, --tilt-sigma-deg)), "
                 "headings (--headings-deg at --tilt-deg), strapdown (4 headings x level + 10 deg "
                 "about 4 axes), articulate (level within 0.02 deg, 6 headings), spin (in situ: turn in place "
                 "through --spin-headings on each slope of --spin-tilts-deg)")
      ->check(CLI::IsMember({"random", "headings", "strapdown", "articulate", "spin"}));
  std::vector<double> spin_tilts_deg{0.0, 5.0, 10.0};
  int spin_headings = 6;
  app.add_option("--spin-tilts-deg", spin_tilts_deg, "spin plan: the slopes turned on")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 30.0))
      ->capture_default_str();
  app.add_option("--spin-headings", spin_headings, "spin plan: headings per slope")
      ->check(CLI::Range(1, 360))
      ->capture_default_str();
  app.add_option("--orientations", orientations, "random plan: number of orientations")
      ->check(CLI::Range(1, 100000));
  app.add_option("--tilt-sigma-deg", tilt_sigma_deg, "random plan: tilt per axis, 1 sigma")
      ->check(CLI::Range(0.0, 30.0));
  app.add_option("--headings-deg", headings_deg, "headings plan: the headings")->delimiter(',');
  app.add_option("--tilt-deg", tilt_deg, "headings plan: tilt about the unit's y axis")
      ->check(CLI::Range(-45.0, 45.0));
  app.add_option("--jitter-deg", jitter_deg, "perturb plan headings and tilts by up to this")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--max-stars", max_stars, "brightest stars per frame")
      ->check(CLI::Range(3, kMaxStars));
  app.add_option("--mag-limit", mag_limit, "faintest visual magnitude")->check(CLI::Range(0.0, 9.0));
  app.add_option("--width-px", camera.width_px, "detector width")->check(CLI::Range(16, 100000));
  app.add_option("--height-px", camera.height_px, "detector height")->check(CLI::Range(16, 100000));
  app.add_option("--pixel-um", pixel_um, "pixel pitch")->check(CLI::Range(0.1, 100.0));
  app.add_option("--focal-mm", focal_mm, "focal length")->check(CLI::Range(1.0, 10000.0));
  Noise noise;
  add_noise_options(app, noise);
  app.add_option("--pressure-hpa", pressure_hpa,
                 "air pressure for refraction, 0 = none (default: config, else 0)")
      ->check(CLI::Range(0.0, 1200.0));
  app.add_option("--air-temp-c", air_temp_c, "air temperature for refraction")
      ->check(CLI::Range(-90.0, 60.0));
  app.add_option("--rh", rh, "relative humidity 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_option("--wavelength-um", wavelength_um, "effective wavelength")
      ->check(CLI::Range(0.3, 2.0));
  app.add_option("--refraction", refraction_model, "refraction model: refco or bennett")
      ->check(CLI::IsMember({"refco", "bennett"}));
  app.add_option("--temp-c", temp_c, "inclinometer temperature at the first frame")
      ->check(CLI::Range(-60.0, 100.0));
  app.add_option("--temp-drift-c-per-h", temp_drift_c_per_h, "inclinometer temperature drift")
      ->check(CLI::Range(-100.0, 100.0));
  app.add_flag("--random-calibration", random_cal,
               "draw the calibration errors (seeded) instead of taking the config's");
  app.add_flag("--ids-only", ids_only,
               "write only star ids (the solver then looks stars up in the built-in catalog)");
  add_seed_option(app, seed);
  double misidentify_rate = 0.0;
  app.add_option("--misidentify-rate", misidentify_rate,
                 "probability per star that the log names its nearest catalog neighbour (V <= "
                 "--mag-limit, within 5 deg) in its place: the tracker fault the integrity test "
                 "must catch")
      ->check(CLI::Range(0.0, 1.0));
  bool force = false;
  app.add_flag("--force", force, "run even when the estimated work (600 s) or log (1 GB) is above the limit");
  app.get_formatter()->column_width(32);
  CLI11_PARSE(app, argc, argv);
  if (const std::string overlap = output_overlap_error({config_path}, {log_path, truth_path});
      !overlap.empty()) {
    std::fprintf(stderr, "dss simulate: %s\n", overlap.c_str());
    return kExitUsage;
  }
  std::string error;
  if (!site_options.resolve(error)) {
    std::fprintf(stderr, "dss simulate: %s\n", error.c_str());
    return kExitUsage;
  }
  const double lat_deg = site_options.site.lat_deg, lon_deg = site_options.site.lon_deg;
  double h_m = site_options.site.h_m;

  host::Config cfg;
  if (!config_path.empty()) {
    const host::ConfigParseResult r = host::load_config_file(config_path, cfg);
    if (!r.ok) {
      std::fprintf(stderr, "dss simulate: %s\n", r.error.c_str());
      return kExitRejected;
    }
  }
  if (!resolve_body_and_height(cfg, body_opt->count() > 0 ? &body : nullptr,
                               site_options.height_given(), h_m, "dss simulate"))
    return kExitRejected;
  const astro::Body& on = astro::body(cfg.body_id);
  const astro::UtcTime t0 = epoch.utc;
  astro::UtcTime t_end = t0;
  t_end.t_utc_us += std::llround(duration_s * 1e6);
  for (const astro::UtcTime& t : {t0, t_end}) {
    // A log that dss solve would refuse is not written.
    if (const std::string e = host::time_span_error(t, astro::LeapSecondTable::builtin()); !e.empty()) {
      std::fprintf(stderr, "dss simulate: the log's time %s %s\n", host::format_iso8601_utc(t).c_str(),
                   e.c_str());
      return kExitUsage;
    }
  }
  if (plan_name == "headings" && (headings_deg.empty() || headings_deg.size() > 10000)) {
    std::fprintf(stderr, "dss simulate: --headings-deg needs 1 to 10000 values\n");
    return 2;
  }
  if (plan_name == "spin" && (spin_tilts_deg.empty() || spin_tilts_deg.size() > 100)) {
    std::fprintf(stderr, "dss simulate: --spin-tilts-deg needs 1 to 100 values\n");
    return 2;
  }

  sim::SceneConfig scene;
  scene.body = cfg.body_id;
  // On Mars and the Moon --lat-deg is planetocentric (of the observer itself); the deflection
  // and the sensors' plumb line are about the ellipsoid normal's latitude (docs/bodies.md).
  const double lat_graphic_rad =
      on.planetocentric_latitude
          ? astro::planetographic_from_planetocentric_rad(on.surface, lat_deg * kRadPerDeg, h_m)
          : lat_deg * kRadPerDeg;
  // The plumb line the sensors see: the site's astronomic vertical under the configured
  // deflection (fixed, or the body's gravity model at the site and start time).
  double xi_rad = cfg.xi_arcsec * kRadPerArcsec, eta_rad = cfg.eta_arcsec * kRadPerArcsec;
  if (cfg.deflection_from_model) {
    const auto model = load_configured_deflection(cfg, error);
    if (!model) {
      std::fprintf(stderr, "dss simulate: %s\n", error.c_str());
      return kExitRejected;
    }
    // The model takes the body's own latitude convention (planetocentric on Mars), as the solve.
    const host::DeflectionAtFix d = deflection_at_site(model)(lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, h_m, t0);
    xi_rad = d.xi_rad;
    eta_rad = d.eta_rad;
  }
  astronomic_site(lat_graphic_rad, lon_deg * kRadPerDeg, xi_rad, eta_rad, scene.lat_rad, scene.lon_rad);
  scene.h_m = h_m;
  scene.c_sa = cfg.c_sa;
  scene.calibration.incl = cfg.incl;
  scene.calibration.dt_s = cfg.dt_s;
  scene.calibration.dphi_rad = cfg.dphi_rad;
  if (random_cal) scene.calibration = random_calibration(seed);
  camera.pixel_pitch_m = pixel_um * 1e-6;
  camera.focal_length_m = focal_mm * 1e-3;
  scene.camera = camera;
  scene.mag_limit = mag_limit;
  scene.max_stars = max_stars;
  // The configuration's noise unless given here (without --config it is the default noise).
  scene.sigma_star_rad = noise.star->count() > 0 ? noise.sigma_star_arcsec * kRadPerArcsec
                                                 : cfg.noise.sigma_star_rad;
  scene.sigma_incl_rad = noise.incl->count() > 0 ? noise.sigma_incl_arcsec * kRadPerArcsec
                                                 : cfg.noise.sigma_incl_rad;
  scene.atmosphere = cfg.atmosphere;
  if (pressure_hpa) {
    scene.atmosphere.pressure_hpa = *pressure_hpa;
    scene.atmosphere.temp_c = air_temp_c;
    scene.atmosphere.rh = rh;
    scene.atmosphere.wavelength_um = wavelength_um;
    scene.atmosphere.model =
        refraction_model == "bennett" ? astro::RefractionModel::kBennett : astro::RefractionModel::kRefco;
  }
  if (!astro::atmosphere_on_body(on, scene.atmosphere)) {
    std::fprintf(stderr, "dss simulate: the %s has no atmosphere: the pressure must be 0\n", on.name);
    return kExitRejected;
  }
  scene.eop = cfg.eop;
  scene.temp_start_c = temp_c;
  scene.temp_drift_c_per_s = temp_drift_c_per_h / 3600.0;
  const double temp_end_c = temp_c + temp_drift_c_per_h * duration_s / 3600.0;
  if (!(temp_end_c >= host::kMinInclTempC && temp_end_c <= host::kMaxInclTempC)) {
    std::fprintf(stderr,
                 "dss simulate: the inclinometer would reach %g deg C by the end, outside the [%g, "
                 "%g] a log may carry; lower --temp-drift-c-per-h or --duration-s\n",
                 temp_end_c, host::kMinInclTempC, host::kMaxInclTempC);
    return 2;
  }

  sim::PlanOptions plan_options;
  sim::parse_plan_kind(plan_name, plan_options.kind);
  plan_options.orientations = orientations;
  plan_options.tilt_sigma_rad = tilt_sigma_deg * kRadPerDeg;
  plan_options.headings_rad.clear();
  for (double h : headings_deg) plan_options.headings_rad.push_back(h * kRadPerDeg);
  plan_options.tilt_rad = tilt_deg * kRadPerDeg;
  plan_options.jitter_rad = jitter_deg * kRadPerDeg;
  plan_options.spin_tilts_rad.clear();
  for (double t : spin_tilts_deg) plan_options.spin_tilts_rad.push_back(t * kRadPerDeg);
  plan_options.spin_headings = spin_headings;
  plan_options.seed = seed;
  const std::vector<sim::PlannedOrientation> plan = sim::make_plan(plan_options);

  const long n_frames = std::max(1L, std::lround(std::floor(duration_s * rate_hz + 1e-9)));
  if (n_frames < static_cast<long>(plan.size())) {
    std::fprintf(stderr,
                 "dss simulate: %ld frames cannot visit the plan's %zu orientations; lengthen "
                 "--duration-s or raise --rate-hz\n",
                 n_frames, plan.size());
    return 2;
  }

  // Measured: 5000 frames of 10 stars in 0.7 s (0.2 ms a frame, rounded up) and 250 + 230
  // bytes a star per frame of log, all held in memory until it is written.
  const auto frames = static_cast<double>(n_frames);
  const WorkEstimate work{frames, "frames", frames * 0.2e-3, frames * (250.0 + 230.0 * max_stars)};
  if (!work_allowed("dss simulate", work, force)) return kExitUsage;
  const sim::StarListSky sky = sim::make_catalog_sky(mag_limit);
  const sim::SceneSimulator simulator(scene, sky);
  sim::Xoshiro256pp rng(seed);
  // Its own stream: the frames are the same with and without the fault.
  std::mt19937_64 fault_rng(seed ^ 0x6d697369646eULL);
  std::string log;
  long written = 0, dropped = 0, misidentified = 0;
  ProgressBar bar("dss simulate");
  for (long k = 0; k < n_frames; ++k) {
    const double elapsed_s = static_cast<double>(k) / rate_hz;
    const astro::UtcTime t{t0.t_utc_us + std::llround(elapsed_s * 1e6), false};
    const auto o = static_cast<std::size_t>(k * static_cast<long>(plan.size()) / n_frames);
    sim::SimulatedFrame frame;
    const Status st = simulator.frame(t, elapsed_s, plan[o], static_cast<int>(o), rng, frame);
    if (st != Status::kOk) {
      ++dropped;
      if (dropped <= 5) {
        std::fprintf(stderr, "dss simulate: frame %ld (orientation %zu) not written: %s\n", k, o,
                     to_string(st));
      }
      continue;
    }
    if (misidentify_rate > 0.0) misidentified += misidentify_stars(frame, misidentify_rate, mag_limit, fault_rng);
    log += host::simulated_frame_json(frame, ids_only).dump();
    log += '\n';
    ++written;
    if ((k & 63) == 0 || k + 1 == n_frames) bar.update(k + 1, n_frames);
  }
  if (written == 0) {
    std::fprintf(stderr, "dss simulate: no frame could be simulated; nothing written\n");
    return 1;
  }
  const ordered_json truth = host::truth_json(lat_deg, lon_deg, h_m, scene.calibration);
  if (!write_outputs(log_path, log, truth_path, truth.dump(2) + "\n")) return kExitRejected;
  std::fprintf(stderr,
               "dss simulate: %ld frames (%zu orientations, plan %s) written to %s, truth to %s%s\n",
               written, plan.size(), plan_name.c_str(), log_path.c_str(), truth_path.c_str(),
               dropped ? " (some frames dropped: too few stars)" : "");
  if (misidentify_rate > 0.0)
    std::fprintf(stderr, "dss simulate: %ld stars misidentified (named as their nearest neighbour)\n", misidentified);
  return 0;
}

}  // namespace dss::tools
