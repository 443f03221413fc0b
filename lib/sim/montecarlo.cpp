#include "sim/montecarlo.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"
#include "sim/synthetic_frame.hpp"

namespace dss::sim {

const char* to_string(TiltModel m) {
  switch (m) {
    case TiltModel::kGaussianPerAxis: return "gaussian-per-axis";
    case TiltModel::kUniformAngle: return "uniform-angle";
    case TiltModel::kUniformCap: return "uniform-cap";
    case TiltModel::kFixedAngle: return "fixed-angle";
  }
  return "unknown";
}

double noise_m_from_rad(const SweepConfig& config, double angle_rad) {
  return angle_rad * mean_radius_m(config.surface, config.lat_rad);
}

double noise_rad_from_m(const SweepConfig& config, double distance_m) {
  return distance_m / mean_radius_m(config.surface, config.lat_rad);
}

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Inclinometer tilts (beta, gamma of eq. 9) for a tilt drawn from the model.
TiltAngles draw_tilt(const OrientationSpec& spec, Xoshiro256pp& rng) {
  const NormalZiggurat& n01 = standard_normal();
  if (spec.tilt_model == TiltModel::kGaussianPerAxis) {
    const double beta = spec.tilt_rad * n01(rng);
    return {beta, spec.tilt_rad * n01(rng)};
  }
  double tilt = spec.tilt_rad;
  if (spec.tilt_model == TiltModel::kUniformAngle) {
    tilt = spec.tilt_rad * rng.uniform();
  } else if (spec.tilt_model == TiltModel::kUniformCap) {
    tilt = std::acos(1.0 - rng.uniform() * (1.0 - std::cos(spec.tilt_rad)));
  }
  // Tilt the unit by `tilt` about a horizontal axis of random azimuth; read beta and gamma back
  // from the gravity direction it then senses (any residual turn about the vertical is a change
  // of heading, and the heading is drawn separately).
  const double az = kTwoPi * rng.uniform();
  const Mat3 c_al = rotation_from_vector(tilt * Vec3(std::cos(az), std::sin(az), 0.0));
  return tilt_from_gravity_a(c_al * Vec3(0.0, 0.0, -1.0));
}

void tangent_pair(const Vec3& v, Vec3& a, Vec3& b) {
  const Vec3 helper = std::fabs(v.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  a = v.cross(helper).normalized();
  b = v.cross(a);
}

double unit_sigma_geo_m2(const StarBatch& batch, const GravitySolution& sol, const Ellipsoid& surface,
                         double star_rad, double incl_rad) {
  FixCovariance cov;
  if (fix_covariance(batch, sol, NoiseModel{star_rad, incl_rad}, surface, cov) != Status::kOk) {
    return 0.0;
  }
  return cov.sigma_geo_m * cov.sigma_geo_m;
}

// Accumulates the fixes of one step.
struct Accumulator {
  Mat2 pred = Mat2::Zero();
  Mat2 emp = Mat2::Zero();
  Vec2 err = Vec2::Zero();
  int n = 0;
  int failed = 0;
};

// `images` noisy images of one geometry. Allocation-free.
void simulate_images(const Geometry& geo, const SweepConfig& config, const StepSpec& step,
                     Xoshiro256pp& rng, StarBatch& batch, Accumulator& acc,
                     std::vector<Vec2>* points) {
  if (geo.status != Status::kOk) {
    acc.failed += step.images_per_orientation;
    return;
  }
  const NormalZiggurat& n01 = standard_normal();
  const NoiseModel noise{step.sigma_star_rad, step.sigma_incl_rad};
  const SolveOptions options{};
  batch = geo.clean;
  const double ss = step.sigma_star_rad, sg = step.sigma_incl_rad;
  for (int img = 0; img < step.images_per_orientation; ++img) {
    for (int i = 0; i < batch.n_stars; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double na = ss * n01(rng), nb = ss * n01(rng);
      const Vec3 s = geo.clean.star_s.row(i).transpose() + na * geo.tangent_a[k] + nb * geo.tangent_b[k];
      batch.star_s.row(i) = s.normalized().transpose();
    }
    const double tx = geo.theta_x_rad + sg * n01(rng);
    const double ty = geo.theta_y_rad + sg * n01(rng);
    Vec3 g_a;
    GravitySolution sol;
    FixCovariance cov;
    if (gravity_a_from_angles(tx, ty, g_a) != Status::kOk) {
      ++acc.failed;
      continue;
    }
    batch.set_gravity(0, config.c_sa * g_a);
    const Status solved = config.unit_norm ? solve_gravity_unit_norm(batch, options, sol)
                                           : solve_gravity(batch, options, sol);
    if (solved != Status::kOk ||
        fix_covariance(batch, sol, noise, config.surface, cov) != Status::kOk) {
      ++acc.failed;
      continue;
    }
    const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
    const Vec2 e =
        north_east_offset_m(config.surface, config.lat_rad, config.lon_rad, ll.lat_rad, ll.lon_rad);
    acc.pred += cov.cov_north_east_m2;
    acc.emp += e * e.transpose();
    acc.err += e;
    ++acc.n;
    if (points != nullptr) points->push_back(e);
  }
}

StepResult run_step(const SkySource& sky, const SweepConfig& config,
                    const OrientationSpec& orientation, const StepSpec& step,
                    std::span<const Geometry> pool, std::uint64_t step_seed,
                    std::atomic<long>& done) {
  Xoshiro256pp rng(step_seed);
  StepResult r;
  std::vector<Geometry> own;
  if (pool.empty()) {
    own.reserve(static_cast<std::size_t>(step.n_orientations));
    for (int j = 0; j < step.n_orientations; ++j) {
      own.push_back(make_geometry(sky, config, orientation, j, rng));
    }
    pool = own;
  }
  if (step.keep_points) {
    r.points_m.reserve(pool.size() * static_cast<std::size_t>(step.images_per_orientation));
  }
  Accumulator acc;
  StarBatch batch;
  double stars = 0.0;
  for (const Geometry& geo : pool) {
    simulate_images(geo, config, step, rng, batch, acc, step.keep_points ? &r.points_m : nullptr);
    stars += geo.clean.n_stars;
    r.star_m2_per_arcsec2 += geo.star_m2_per_arcsec2;
    r.incl_m2_per_arcsec2 += geo.incl_m2_per_arcsec2;
    done.fetch_add(step.images_per_orientation, std::memory_order_relaxed);
  }
  const double n_geo = static_cast<double>(pool.size());
  r.mean_stars = stars / n_geo;
  r.star_m2_per_arcsec2 /= n_geo;
  r.incl_m2_per_arcsec2 /= n_geo;
  r.heading_rad = pool.front().heading_rad;
  r.tilt_rad = pool.front().tilt_rad;
  r.n_fixes = acc.n;
  r.n_failed = acc.failed;
  if (acc.n > 0) {
    r.pred_cov_m2 = acc.pred / acc.n;
    r.emp_cov_m2 = acc.emp / acc.n;
    r.mean_error_m = acc.err / acc.n;
  }
  return r;
}

}  // namespace

Geometry make_geometry(const SkySource& sky, const SweepConfig& config,
                       const OrientationSpec& spec, int j, Xoshiro256pp& rng) {
  Geometry geo;
  SyntheticScene scene;
  scene.lat_rad = config.lat_rad;
  scene.lon_rad = config.lon_rad;
  scene.c_sa = config.c_sa;
  scene.heading_rad = spec.headings_rad.empty()
                          ? kTwoPi * rng.uniform()
                          : spec.headings_rad[static_cast<std::size_t>(j) % spec.headings_rad.size()];
  const TiltAngles tilt = spec.tilt_rad > 0.0 ? draw_tilt(spec, rng) : TiltAngles{};
  scene.beta_rad = tilt.beta_rad;
  scene.gamma_rad = tilt.gamma_rad;
  geo.heading_rad = scene.heading_rad;

  const Mat3 c_fs = scene_c_fs(scene);
  geo.era_rad = spec.random_sky ? kTwoPi * rng.uniform() : config.era_rad;
  const Mat3 c_fi = rot3(geo.era_rad);
  const Mat3 c_si = c_fs.transpose() * c_fi;
  const Vec3 g_f = gravity_f_from_lat_lon(config.lat_rad, config.lon_rad);
  const Vec3 g_s = c_fs.transpose() * g_f;
  geo.tilt_rad = std::acos(std::fmin(1.0, -g_s.z()));  // boresight +z_S against "up" = -g

  std::array<FieldStar, kMaxStars> field;
  const int n = sky.brightest_in_field(
      c_si, config.camera, config.mag_limit,
      std::span<FieldStar>(field.data(), static_cast<std::size_t>(std::min(config.max_stars, kMaxStars))));
  if (n < 3) {
    geo.status = Status::kTooFewStars;
    geo.clean.reset(0, 1);
    return geo;
  }
  geo.clean.reset(n, 1);
  for (int i = 0; i < n; ++i) {
    const FieldStar& f = field[static_cast<std::size_t>(i)];
    const Vec3 s_s = f.s_s.normalized();
    geo.clean.set_star(i, c_fi * f.dir_i, s_s, 0);
    tangent_pair(s_s, geo.tangent_a[static_cast<std::size_t>(i)],
                 geo.tangent_b[static_cast<std::size_t>(i)]);
  }
  const Vec3 g_a = config.c_sa.transpose() * g_s;
  angles_from_gravity_a(g_a, geo.theta_x_rad, geo.theta_y_rad);
  geo.clean.set_gravity(0, g_s);
  GravitySolution sol;
  geo.status = solve_gravity(geo.clean, SolveOptions{}, sol);
  if (geo.status != Status::kOk) return geo;
  geo.star_m2_per_arcsec2 = unit_sigma_geo_m2(geo.clean, sol, config.surface, kRadPerArcsec, 0.0);
  geo.incl_m2_per_arcsec2 = unit_sigma_geo_m2(geo.clean, sol, config.surface, 0.0, kRadPerArcsec);
  return geo;
}

std::vector<StepResult> run_sweep(const SkySource& sky, const SweepConfig& config,
                                  const OrientationSpec& orientation,
                                  std::span<const StepSpec> steps, std::span<const Geometry> pool,
                                  const std::function<void(long, long)>& progress) {
  std::vector<StepResult> results(steps.size());
  long total = 0;
  for (const StepSpec& s : steps) {
    const long geos = pool.empty() ? s.n_orientations : static_cast<long>(pool.size());
    total += geos * s.images_per_orientation;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<long> done{0};
  std::atomic<int> running{0};
  std::mutex mutex;
  std::condition_variable finished;
  auto worker = [&]() {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= steps.size()) break;
      results[k] = run_step(sky, config, orientation, steps[k], pool,
                            splitmix64(config.seed ^ splitmix64(k + 1)), done);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    running.fetch_sub(1);
    finished.notify_all();
  };
  const int n_threads = std::max(1, config.threads);
  running = n_threads;
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(n_threads));
  for (int t = 0; t < n_threads; ++t) threads.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(100),
                              [&] { return running.load() == 0; })) {
      if (progress) progress(done.load(), total);
    }
  }
  for (std::thread& t : threads) t.join();
  if (progress) progress(done.load(), total);
  return results;
}

}  // namespace dss::sim
