// `dss montecarlo`: the paper's Monte Carlo of §5 (Fig. 7-10). Star fields through the pinhole
// camera from a sky source, noise on every star and on the inclinometer, one solve with its
// covariance per image, and CSV tables of predicted against empirical scatter in DIR.
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hil/fault_montecarlo.hpp"
#include "astro/body.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/montecarlo.hpp"
#include "sim/performance_map.hpp"
#include "sim/sky_source.hpp"
#include "tools/montecarlo_integrity.hpp"
#include "tools/output_file.hpp"
#include "tools/progress_bar.hpp"
#include "tools/work_budget.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

using sim::Geometry;
using sim::OrientationSpec;
using sim::StepResult;
using sim::StepSpec;
using sim::SweepConfig;
using sim::TiltModel;

struct Options {
  int figure = 7;  // 0: the integrity figure
  std::string figure_name;
  bool quick = false;
  std::string out_dir;
  int threads = 0;
  std::uint64_t seed = defaults::kSeed;
  std::string sky = "catalog", body;
  double era_deg = 0.0;
  int max_stars = 10;
  double mag_limit = 9.0;
  int steps = 0, images = 0;  // 0: the figure's size (quick or full)
  double noise_min_m = 6.0, noise_max_m = 1800.0;
  std::vector<double> headings_deg{0.0, 90.0, 180.0, 270.0};
  double tilt_sigma_deg = 2.0;
  double fig9_noise_m = 300.0;
  int grid = 0, trials = 0;
  double grid_min_arcsec = 0.1, grid_max_arcsec = 20.0;
  std::string write_sky;
  bool unit_norm = false;
  bool fixed_sky = false;
  long frames = 0;  // integrity: 0 = 100 000 (quick 5 000)
  hil::FaultMonteCarloOptions faults;
};

// The sizes of each figure (options, else the figure's default or --quick size).
int sweep_steps(const Options& o) { return o.steps > 0 ? o.steps : (o.quick ? 60 : 300); }
int sweep_images(const Options& o) { return o.images > 0 ? o.images : (o.quick ? 250 : 500); }
int fig9_images(const Options& o) { return o.images > 0 ? o.images : 500; }
int map_grid(const Options& o) { return o.grid > 0 ? o.grid : (o.quick ? 9 : 31); }
int map_trials(const Options& o) { return o.trials > 0 ? o.trials : (o.quick ? 100 : 500); }

// Solves the run makes; each costs about 0.3 us per star on one core (fig 7, 400 000 images of
// 10 stars: 641 000 fixes/s on one thread; rounded up).
WorkEstimate montecarlo_work(const Options& o, int threads) {
  double solves = 0.0;
  switch (o.figure) {
    case 7: solves = 1.0 * sweep_steps(o) * sweep_images(o); break;
    case 8: solves = 1.0 * sweep_steps(o) * sweep_images(o) * static_cast<double>(o.headings_deg.size()); break;
    case 9: solves = fig9_images(o); break;
    // About 1.5 ms a frame: the sky scan, then the pipeline with its test and exclusion.
    case 0: {
      const auto frames = static_cast<double>(o.faults.frames);
      return {frames, "frames", frames * 1.5e-3, 0.0};
    }
    default: solves = 2.0 * map_grid(o) * map_grid(o) * map_trials(o); break;
  }
  return {solves, "solves", solves * 0.3e-6 * o.max_stars / threads, 0.0};
}

std::string fmt(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

// Square roots of the eigenvalues, largest first.
Vec2 principal_sigmas(const Mat2& c) {
  const Vec2 l = Eigen::SelfAdjointEigenSolver<Mat2>(c).eigenvalues();
  return {std::sqrt(std::fmax(0.0, l(1))), std::sqrt(std::fmax(0.0, l(0)))};
}

struct Timer {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

void report_throughput(const char* what, long fixes, double seconds, int threads) {
  std::fprintf(stderr, "dss montecarlo: %s: %ld fixes in %.3f s on %d threads: %.0f fixes/s\n",
               what, fixes, seconds, threads, static_cast<double>(fixes) / seconds);
}

// A run in which no image gave a fix writes no table (it would be all zeros).
int no_fixes(const char* what, const Options& o) {
  std::fprintf(stderr, "dss montecarlo: %s: no image gave a fix (too few stars of V <= %.1f in the "
               "field); nothing written\n", what, o.mag_limit);
  return kExitRejected;
}

long count_fixes(const std::vector<StepResult>& results) {
  long n = 0;
  for (const StepResult& r : results) n += r.n_fixes;
  return n;
}

std::string sweep_csv(const SweepConfig& config, std::span<const StepSpec> steps,
                      const std::vector<StepResult>& results) {
  std::string csv =
      "step,noise_m,sigma_star_arcsec,sigma_incl_arcsec,heading_deg,tilt_deg,n_stars,n_fixes,"
      "n_failed,pred_north_m,pred_east_m,emp_north_m,emp_east_m,pred_geo_m,emp_geo_m,"
      "pred_major_m,pred_minor_m,emp_major_m,emp_minor_m,mean_north_m,mean_east_m\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const StepResult& r = results[k];
    const Vec2 pp = principal_sigmas(r.pred_cov_m2), pe = principal_sigmas(r.emp_cov_m2);
    csv += fmt("%zu,%.4f,%.5f,%.5f,%.3f,%.4f,%.2f,%d,%d,", k,
               sim::noise_m_from_rad(config, steps[k].sigma_star_rad),
               steps[k].sigma_star_rad * kArcsecPerRad, steps[k].sigma_incl_rad * kArcsecPerRad,
               r.heading_rad * kDegPerRad, r.tilt_rad * kDegPerRad, r.mean_stars, r.n_fixes,
               r.n_failed);
    csv += fmt("%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
               std::sqrt(r.pred_cov_m2(0, 0)), std::sqrt(r.pred_cov_m2(1, 1)),
               std::sqrt(r.emp_cov_m2(0, 0)), std::sqrt(r.emp_cov_m2(1, 1)),
               std::sqrt(r.pred_cov_m2.trace()), std::sqrt(r.emp_cov_m2.trace()), pp(0), pp(1),
               pe(0), pe(1), r.mean_error_m(0), r.mean_error_m(1));
  }
  return csv;
}

// Median over the steps of predicted / empirical, for the summary line.
double median_ratio(const std::vector<StepResult>& results, int which) {
  std::vector<double> v;
  for (const StepResult& r : results) {
    if (r.n_fixes == 0) continue;
    const double p = which < 2 ? r.pred_cov_m2(which, which) : r.pred_cov_m2.trace();
    const double e = which < 2 ? r.emp_cov_m2(which, which) : r.emp_cov_m2.trace();
    if (e > 0.0) v.push_back(std::sqrt(p / e));
  }
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

int run_sweep_figure(const Options& o, const sim::SkySource& sky, SweepConfig config) {
  const bool fig8 = o.figure == 8;
  OrientationSpec orient;
  int n_orient = 1;
  if (fig8) {
    orient.tilt_rad = 0.0;
    for (double h : o.headings_deg) orient.headings_rad.push_back(h * kRadPerDeg);
    n_orient = static_cast<int>(orient.headings_rad.size());
  } else {
    orient.tilt_model = TiltModel::kGaussianPerAxis;
    orient.tilt_rad = o.tilt_sigma_deg * kRadPerDeg;
  }
  const int n_steps = sweep_steps(o);
  const int images = sweep_images(o);
  const std::vector<StepSpec> steps =
      sim::equal_noise_steps(config, n_steps, o.noise_min_m, o.noise_max_m, n_orient, images);
  ProgressBar bar(fig8 ? "fig8" : "fig7");
  const Timer timer;
  const std::vector<StepResult> results = sim::run_sweep(
      sky, config, orient, steps, {}, [&](long d, long t) { bar.update(d, t); });
  const double secs = timer.seconds();
  if (count_fixes(results) == 0) return no_fixes(fig8 ? "fig8" : "fig7", o);
  const std::string name = fig8 ? "fig8.csv" : "fig7.csv";
  if (!write_montecarlo_table(std::filesystem::path(o.out_dir) / name, sweep_csv(config, steps, results))) {
    return 1;
  }
  std::fprintf(stderr,
               "dss montecarlo: median predicted/empirical over %d steps: north %.3f, east %.3f, "
               "sigma_geo %.3f\n",
               n_steps, median_ratio(results, 0), median_ratio(results, 1),
               median_ratio(results, 2));
  report_throughput(fig8 ? "fig8" : "fig7", count_fixes(results), secs, config.threads);
  return 0;
}

// 3-sigma ellipse and principal axes of a north/east covariance, as (curve, north, east) rows.
std::string ellipse_rows(const char* name, const Mat2& cov, const Vec2& centre) {
  Eigen::SelfAdjointEigenSolver<Mat2> eig(cov);
  const Vec2 l = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Mat2 v = eig.eigenvectors();
  std::string rows;
  constexpr int kPoints = 180;
  for (int i = 0; i <= kPoints; ++i) {
    const double a = kTwoPi * i / kPoints;
    const Vec2 p = centre + 3.0 * (std::cos(a) * l(1) * v.col(1) + std::sin(a) * l(0) * v.col(0));
    rows += fmt("%s_3sigma,%.4f,%.4f\n", name, p(0), p(1));
  }
  for (int axis = 1; axis >= 0; --axis) {
    const char* label = axis == 1 ? "major" : "minor";
    for (double sgn : {-1.0, 1.0}) {
      const Vec2 p = centre + sgn * 3.0 * l(axis) * v.col(axis);
      rows += fmt("%s_%s_axis,%.4f,%.4f\n", name, label, p(0), p(1));
    }
  }
  return rows;
}

int run_fig9(const Options& o, const sim::SkySource& sky, SweepConfig config) {
  OrientationSpec orient;
  orient.tilt_rad = o.tilt_sigma_deg * kRadPerDeg;
  const double sigma = sim::noise_rad_from_m(config, o.fig9_noise_m);
  const int images = fig9_images(o);
  const StepSpec step{sigma, sigma, 1, images, true};
  const Timer timer;
  const std::vector<StepResult> results = sim::run_sweep(sky, config, orient, {&step, 1}, {}, {});
  const double secs = timer.seconds();
  const StepResult& r = results.front();
  if (r.n_fixes == 0) return no_fixes("fig9", o);
  std::string points = "north_m,east_m\n";
  for (const Vec2& p : r.points_m) points += fmt("%.4f,%.4f\n", p(0), p(1));
  std::string curves = "curve,north_m,east_m\n";
  curves += ellipse_rows("predicted", r.pred_cov_m2, Vec2::Zero());
  curves += ellipse_rows("empirical", r.emp_cov_m2 - r.mean_error_m * r.mean_error_m.transpose(),
                         r.mean_error_m);
  const Vec2 pp = principal_sigmas(r.pred_cov_m2), pe = principal_sigmas(r.emp_cov_m2);
  const std::string summary = fmt(
      "noise_m,sigma_star_arcsec,sigma_incl_arcsec,heading_deg,tilt_deg,n_stars,n_fixes,"
      "pred_major_m,pred_minor_m,emp_major_m,emp_minor_m,pred_geo_m,emp_geo_m\n"
      "%.3f,%.5f,%.5f,%.3f,%.4f,%.0f,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n",
      o.fig9_noise_m, sigma * kArcsecPerRad, sigma * kArcsecPerRad, r.heading_rad * kDegPerRad,
      r.tilt_rad * kDegPerRad, r.mean_stars, r.n_fixes, pp(0), pp(1), pe(0), pe(1),
      std::sqrt(r.pred_cov_m2.trace()), std::sqrt(r.emp_cov_m2.trace()));
  const std::filesystem::path dir(o.out_dir);
  if (!write_montecarlo_table(dir / "fig9_points.csv", points) || !write_montecarlo_table(dir / "fig9_ellipse.csv", curves) ||
      !write_montecarlo_table(dir / "fig9_summary.csv", summary)) {
    return 1;
  }
  std::fprintf(stderr, "dss montecarlo: fig9: principal sigmas predicted %.1f / %.1f m, "
               "empirical %.1f / %.1f m\n", pp(0), pp(1), pe(0), pe(1));
  report_throughput("fig9", r.n_fixes, secs, config.threads);
  return 0;
}

struct Mechanization {
  const char* name;
  TiltModel model;
  double tilt_deg;
  double paper_ratio;       // eq. 63-64
  double own_incl_arcsec;   // the paper's inclinometer for this mechanization (red dot)
  double paper_sigma_geo_m; // the paper's prediction for its own sensors
};

int run_fig10(const Options& o, const sim::SkySource& sky, SweepConfig config) {
  // Paper §5: strapdown leveled within 10 deg (wide-range inclinometer RMSE 0.0038 deg), and
  // articulate within 0.02 deg (repeatability 0.001 deg = 3.6"); star tracker 7.2" for both.
  const Mechanization mechs[] = {
      {"strapdown", TiltModel::kUniformAngle, 10.0, 1.3, 0.0038 * 3600.0, 1580.0},
      {"articulate", TiltModel::kUniformAngle, 0.02, 1.5, defaults::kSigmaInclArcsec, 241.0},
  };
  const int grid = map_grid(o);
  const int trials = map_trials(o);
  const std::vector<StepSpec> steps = sim::grid_steps(grid, o.grid_min_arcsec, o.grid_max_arcsec);
  std::string map =
      "mechanization,sigma_star_arcsec,sigma_incl_arcsec,pred_geo_m,emp_geo_m,n_fixes\n";
  std::string thresholds =
      "mechanization,tilt_model,tilt_deg,sky,source,ratio,paper_ratio,star_100m_arcsec,"
      "incl_100m_arcsec,star_25m_arcsec,incl_25m_arcsec,own_sensors_geo_m,paper_own_geo_m,"
      "n\n";
  auto threshold_row = [&](const Mechanization& m, const char* model, double tilt_deg,
                           const char* sky_mode, const char* source, const sim::NoiseSplit& s) {
    thresholds += fmt("%s,%s,%.4f,%s,%s,%.4f,%.2f,%.4f,%.4f,%.4f,%.4f,%.2f,%.1f,%d\n", m.name,
                      model, tilt_deg, sky_mode, source, s.ratio(), m.paper_ratio, s.star_arcsec_for(100.0),
                      s.incl_arcsec_for(100.0), s.star_arcsec_for(25.0), s.incl_arcsec_for(25.0),
                      s.sigma_geo_m(defaults::kSigmaStarArcsec, m.own_incl_arcsec), m.paper_sigma_geo_m, s.n);
  };
  long fixes = 0;
  const Timer timer;
  std::uint64_t salt = 0;
  for (const Mechanization& m : mechs) {
    OrientationSpec orient;
    orient.tilt_model = m.model;
    orient.tilt_rad = m.tilt_deg * kRadPerDeg;
    orient.random_sky = !o.fixed_sky;
    const std::vector<Geometry> pool = sim::draw_pool(sky, config, orient, trials, o.seed + ++salt);
    ProgressBar bar(m.name);
    const std::vector<StepResult> results = sim::run_sweep(
        sky, config, orient, steps, pool, [&](long d, long t) { bar.update(d, t); });
    fixes += count_fixes(results);
    for (std::size_t k = 0; k < steps.size(); ++k) {
      map += fmt("%s,%.5f,%.5f,%.4f,%.4f,%d\n", m.name, steps[k].sigma_star_rad * kArcsecPerRad,
                 steps[k].sigma_incl_rad * kArcsecPerRad, std::sqrt(results[k].pred_cov_m2.trace()),
                 std::sqrt(results[k].emp_cov_m2.trace()), results[k].n_fixes);
    }
    const char* sky_mode = o.fixed_sky ? "fixed" : "random";
    threshold_row(m, to_string(m.model), m.tilt_deg, sky_mode, "map-predicted",
                  sim::predicted_split(pool));
    threshold_row(m, to_string(m.model), m.tilt_deg, sky_mode, "map-empirical",
                  sim::empirical_split(steps, results));
  }
  // How far the threshold moves with the tilt distribution (the paper does not say which it
  // used), and with the sky: a random sidereal time per orientation, or the one sky of --era-deg.
  struct Variant {
    const Mechanization* mech;
    TiltModel model;
    double tilt_deg;
  };
  const Variant variants[] = {
      {&mechs[0], TiltModel::kUniformAngle, 10.0},  {&mechs[0], TiltModel::kUniformCap, 10.0},
      {&mechs[0], TiltModel::kFixedAngle, 10.0},    {&mechs[0], TiltModel::kGaussianPerAxis, 5.0},
      {&mechs[1], TiltModel::kUniformAngle, 0.02},  {&mechs[1], TiltModel::kUniformCap, 0.02},
      {&mechs[1], TiltModel::kFixedAngle, 0.0},     {&mechs[1], TiltModel::kGaussianPerAxis, 2.0},
  };
  const int variant_trials = o.quick ? 300 : 4000;
  for (const bool random_sky : {true, false}) {
    for (const Variant& v : variants) {
      OrientationSpec orient;
      orient.tilt_model = v.model;
      orient.tilt_rad = v.tilt_deg * kRadPerDeg;
      orient.random_sky = random_sky;
      const std::vector<Geometry> pool =
          sim::draw_pool(sky, config, orient, variant_trials, o.seed + ++salt);
      threshold_row(*v.mech, to_string(v.model), v.tilt_deg, random_sky ? "random" : "fixed",
                    "predicted", sim::predicted_split(pool));
    }
  }
  const double secs = timer.seconds();
  if (fixes == 0) return no_fixes("fig10", o);
  const std::filesystem::path dir(o.out_dir);
  if (!write_montecarlo_table(dir / "fig10_map.csv", map) || !write_montecarlo_table(dir / "fig10_threshold.csv", thresholds)) {
    return 1;
  }
  std::fputs(thresholds.c_str(), stdout);
  report_throughput("fig10", fixes, secs, config.threads);
  return finish_stdout("dss montecarlo", kExitOk);
}

// The integrity figure's options: its size, the faults and the integrity settings (the ranges of
// SET_INTEGRITY, docs/integrity.md).
void add_integrity_options(CLI::App& app, Options& o) {
  auto& f = o.faults;
  app.add_option("--frames", o.frames, "integrity: frames (default 100 000, quick 5 000)")->check(CLI::Range(1L, 100000000L));
  app.add_option("--fault-rate", f.fault_rate, "integrity: probability of one fault per frame, the classes in turn")
      ->check(CLI::Range(0.0, 1.0));
  const struct {
    const char* flag;
    hil::StarFault fault;
    const char* what;
  } classes[] = {
      {"--misidentify-rate", hil::StarFault::kMisidentified, "a misidentified star (0.1-3 deg)"},
      {"--catalog-offset-rate", hil::StarFault::kCatalogOff, "a catalog place 30\"-5' off"},
      {"--swap-rate", hil::StarFault::kSwapped, "two swapped ids"},
      {"--stuck-rate", hil::StarFault::kStuck, "a stuck list"},
      {"--hot-pixel-rate", hil::StarFault::kHotPixel, "a hot pixel (a false star)"},
  };
  for (const auto& c : classes)
    app.add_option(c.flag, f.class_rate[static_cast<std::size_t>(c.fault)],
                   std::string("integrity: probability per frame of ") + c.what + " (any of these replaces --fault-rate)")
        ->check(CLI::Range(0.0, 1.0));
  app.add_option("--p-false-alarm", f.integrity.p_false_alarm, "integrity: the test's false-alarm probability")
      ->check(CLI::Range(1e-9, 0.5));
  app.add_option("--integrity-risk", f.integrity.integrity_risk, "integrity: risk of the protection level")
      ->check(CLI::Range(1e-12, 0.5));
  app.add_option("--p-fault-per-star", f.integrity.p_fault_per_star, "integrity: prior fault probability of a star")
      ->check(CLI::Range(1e-9, 0.5));
  app.add_option("--max-excluded", f.integrity.max_excluded, "integrity: stars one frame may lose to exclusion")
      ->check(CLI::Range(0, 4));
}

}  // namespace

int run_montecarlo(int argc, char** argv) {
  CLI::App app{"Monte Carlo of the fix error against the covariance model (paper §5, Fig. 7-10); "
               "CSV tables in --out."};
  app.name("dss montecarlo");
  Options o;
  app.add_option("--figure", o.figure_name, "paper figure: 7 (random orientations), 8 (fixed headings), "
                 "9 (one step's scatter and 3-sigma ellipse), 10 (performance map); or integrity "
                 "(false-alarm, missed-detection and exclusion rates with tracker faults)")
      ->required()->check(CLI::IsMember({"7", "8", "9", "10", "integrity"}));
  app.add_option("--out", o.out_dir, "output directory (created)")->required();
  app.add_flag("--quick", o.quick, "small sizes, for tests");
  app.add_option("--threads", o.threads, "worker threads (default: all cores; results do not depend on it)")
      ->check(CLI::Range(1, 256));
  add_seed_option(app, o.seed);
  app.add_option("--sky", o.sky,
                 "star source: catalog (the built-in catalog, J2000 positions) or synthetic "
                 "(uniform sky with the real sky's counts per magnitude)")
      ->check(CLI::IsMember({"catalog", "synthetic"}));
  SiteOptions site_options(app, SiteHeight::kNone, SiteNeed::kDefaulted);
  add_body_option(app, o.body, kBodiesWithModels);
  app.add_option("--era-deg", o.era_deg, "Earth rotation angle (which sky is overhead)");
  app.add_option("--max-stars", o.max_stars, "brightest stars used per image")
      ->check(CLI::Range(3, kMaxStars));
  app.add_option("--mag-limit", o.mag_limit, "faintest visual magnitude")->check(CLI::Range(2.0, 10.0));
  app.add_option("--steps", o.steps, "fig 7/8: noise steps (default 300, quick 60)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--images", o.images, "fig 7/8/9: images per orientation (default 500, quick 250)")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--noise-min-m", o.noise_min_m, "fig 7/8: smallest equivalent noise")
      ->check(CLI::Range(0.001, 1e6));
  app.add_option("--noise-max-m", o.noise_max_m, "fig 7/8: largest equivalent noise")
      ->check(CLI::Range(0.001, 1e6));
  app.add_option("--headings-deg", o.headings_deg, "fig 8: the fixed headings")->delimiter(',');
  app.add_option("--tilt-sigma-deg", o.tilt_sigma_deg, "fig 7/9: boresight tilt per axis, 1 sigma")
      ->check(CLI::Range(0.0, 30.0));
  app.add_option("--fig9-noise-m", o.fig9_noise_m, "fig 9: equivalent noise of the step")
      ->check(CLI::Range(0.001, 1e6));
  app.add_option("--grid", o.grid, "fig 10: points per noise axis (default 31, quick 9)")
      ->check(CLI::Range(2, 1000));
  app.add_option("--trials", o.trials, "fig 10: orientations per map point (default 500, quick 100)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--grid-min-arcsec", o.grid_min_arcsec, "fig 10: smallest noise on each axis")
      ->check(CLI::Range(1e-3, 3600.0));
  app.add_option("--grid-max-arcsec", o.grid_max_arcsec, "fig 10: largest noise on each axis")
      ->check(CLI::Range(1e-3, 3600.0));
  app.add_option("--write-sky", o.write_sky,
                 "also write the sky used (id,x,y,z,v_mag in F_I, brightest first) to this CSV");
  app.add_flag("--fixed-sky", o.fixed_sky,
               "fig 10: every orientation under the sky of --era-deg (default: each at a random "
               "sidereal time)");
  app.add_flag("--unit-norm", o.unit_norm,
               "solve with the exact unit-norm solve (eq. 17-22) instead of eq. 25");
  add_integrity_options(app, o);
  bool force = false;
  app.add_flag("--force", force, "run even when the estimated work is above the limit (600 s)");
  app.get_formatter()->column_width(34);
  CLI11_PARSE(app, argc, argv);
  o.figure = o.figure_name == "integrity" ? 0 : std::stoi(o.figure_name);
  o.faults.frames = o.frames > 0 ? o.frames : (o.quick ? 5000 : 100000);
  o.faults.seed = o.seed;
  std::string error;
  if (!site_options.resolve(error)) {
    std::fprintf(stderr, "dss montecarlo: %s\n", error.c_str());
    return 2;
  }
  if (o.noise_max_m < o.noise_min_m || o.grid_max_arcsec < o.grid_min_arcsec) {
    std::fprintf(stderr, "dss montecarlo: a range's maximum is below its minimum\n");
    return 2;
  }
  if (o.headings_deg.empty() || o.headings_deg.size() > 360) {
    std::fprintf(stderr, "dss montecarlo: --headings-deg needs 1 to 360 values\n");
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "dss montecarlo: cannot create %s: %s\n", o.out_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }

  // Off the Earth the site's latitude is planetocentric (docs/bodies.md); the geometry stands on
  // the surface normal, and every metre is on the body's surface (1" = 16.4 m on Mars).
  astro::BodyId body_id = astro::BodyId::kEarth;
  astro::body_from_name(o.body, body_id);
  const astro::Body& body = astro::body(body_id);
  SweepConfig config;
  config.surface = body.surface;
  config.lat_rad = site_options.site.lat_deg * kRadPerDeg;
  if (body.planetocentric_latitude)
    config.lat_rad = astro::planetographic_from_planetocentric_rad(body.surface, config.lat_rad, 0.0);
  config.lon_rad = site_options.site.lon_deg * kRadPerDeg;
  config.era_rad = o.era_deg * kRadPerDeg;
  config.max_stars = o.max_stars;
  config.mag_limit = o.mag_limit;
  config.seed = o.seed;
  config.unit_norm = o.unit_norm;
  const unsigned hw = std::thread::hardware_concurrency();
  config.threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 1);

  if (!work_allowed("dss montecarlo", montecarlo_work(o, config.threads), force)) return kExitUsage;
  if (o.figure == 0) return run_integrity_figure(o.faults, o.out_dir);
  const Timer sky_timer;
  const sim::StarListSky sky = o.sky == "catalog" ? sim::make_catalog_sky(o.mag_limit)
                                                  : sim::make_synthetic_sky(o.mag_limit, o.seed);
  std::fprintf(stderr, "dss montecarlo: %s, 1\" = %.2f m; sky: %s, %zu stars V <= %.1f (%.2f s); camera %.1f x %.1f deg\n",
               o.body.c_str(), sim::noise_m_from_rad(config, kRadPerArcsec), o.sky.c_str(), sky.stars().size(), o.mag_limit, sky_timer.seconds(),
               config.camera.full_fov_x_rad() * kDegPerRad,
               config.camera.full_fov_y_rad() * kDegPerRad);
  if (sky.stars().size() < 3) {
    std::fprintf(stderr, "dss montecarlo: the sky has %zu stars of V <= %.1f: no image can be "
                 "solved (a fix needs 3 stars); raise --mag-limit\n", sky.stars().size(), o.mag_limit);
    return kExitRejected;
  }
  if (!o.write_sky.empty()) {
    std::string csv = "id,x,y,z,v_mag\n";
    for (const sim::SkyStar& st : sky.stars()) {
      csv += fmt("%u,%.12f,%.12f,%.12f,%.3f\n", st.id, st.dir_i.x(), st.dir_i.y(), st.dir_i.z(),
                 st.v_mag);
    }
    if (!write_montecarlo_table(o.write_sky, csv)) return 1;
  }
  switch (o.figure) {
    case 7:
    case 8: return run_sweep_figure(o, sky, config);
    case 9: return run_fig9(o, sky, config);
    default: return run_fig10(o, sky, config);
  }
}

}  // namespace dss::tools
