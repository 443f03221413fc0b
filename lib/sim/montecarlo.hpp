#pragma once
// Monte Carlo of the sextant's fix error against the covariance model (paper §5, Fig. 7-10).
// A *geometry* is one orientation of the sextant at the site: its heading and tilt, the
// brightest stars the camera sees there (from a SkySource), the true star directions in F_S and
// F_F, the true inclinometer angles, and the covariance per unit noise of each sensor. A *step*
// adds noise of one (sigma_s, sigma_g) to one or more geometries many times; each noisy image
// is solved (eq. 25) with its covariance (eq. 46-52), and the step keeps the mean predicted
// north/east covariance and the empirical second moment of the error about the truth.
// Host only (threads, heap); the per-image work itself allocates nothing.
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "core/defaults.hpp"
#include "core/geodesy.hpp"
#include "core/star_batch.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "sim/pinhole_camera.hpp"
#include "sim/random.hpp"
#include "sim/sky_source.hpp"

namespace dss::sim {

enum class TiltModel : std::uint8_t {
  kGaussianPerAxis,  // inclinometer tilts beta, gamma ~ N(0, tilt) each (boresight near zenith)
  kUniformAngle,     // tilt angle uniform in [0, tilt], azimuth uniform
  kUniformCap,       // boresight uniform over the spherical cap of radius tilt
  kFixedAngle,       // tilt angle exactly `tilt`, azimuth uniform
};

const char* to_string(TiltModel m);

struct OrientationSpec {
  TiltModel tilt_model = TiltModel::kGaussianPerAxis;
  double tilt_rad = 2.0 * kRadPerDeg;
  // Empty: heading uniform in [0, 2 pi). Otherwise orientation j of a step has heading j mod size.
  std::vector<double> headings_rad;
  // Each geometry at its own random Earth rotation angle (a random sidereal time, so a random
  // patch of the site's sky) instead of config.era_rad: averages over star geometries.
  bool random_sky = false;
};

struct SweepConfig {
  // The site on the body's reference surface (docs/bodies.md): lat_rad is the latitude of the
  // surface normal (geodetic; planetographic on Mars), and metres are on `surface`.
  Ellipsoid surface = kWgs84;
  double lat_rad = defaults::kSiteLatDeg * kRadPerDeg;
  double lon_rad = defaults::kSiteLonDeg * kRadPerDeg;
  double era_rad = 0.0;  // Earth rotation angle: C_FI = R3(era) places the sky over the site
  Mat3 c_sa = Mat3::Identity();
  PinholeCamera camera;
  double mag_limit = 9.0;
  int max_stars = 10;
  std::uint64_t seed = 1;
  int threads = 2;
  // Solve each image with the exact unit-norm solve (eq. 17-22) instead of eq. 25. The
  // covariance model stays that of eq. 46-52 (derived for eq. 25).
  bool unit_norm = false;
};

struct Geometry {
  Status status = Status::kNoData;  // kOk, or kTooFewStars when fewer than 3 stars are in view
  double heading_rad = 0.0;
  double tilt_rad = 0.0;            // angle of the boresight from the zenith
  double era_rad = 0.0;             // Earth rotation angle used (C_FI = R3(era))
  StarBatch clean;                  // true s_F, s_S and g_S (one frame)
  std::array<Vec3, kMaxStars> tangent_a{}, tangent_b{};  // orthonormal pair normal to each s_S
  double theta_x_rad = 0.0, theta_y_rad = 0.0;          // true inclinometer angles
  // Predicted sigma_geo^2 (m^2) for 1 arcsec of star noise alone and of inclinometer noise alone,
  // at the true geometry: the covariance is linear in sigma_s^2 and sigma_g^2.
  double star_m2_per_arcsec2 = 0.0;
  double incl_m2_per_arcsec2 = 0.0;
};

// One orientation drawn from `spec` (orientation index j picks the heading from a fixed list).
Geometry make_geometry(const SkySource& sky, const SweepConfig& config,
                       const OrientationSpec& spec, int j, Xoshiro256pp& rng);

struct StepSpec {
  double sigma_star_rad = 0.0;
  double sigma_incl_rad = 0.0;
  int n_orientations = 1;          // geometries drawn for this step (ignored with a shared pool)
  int images_per_orientation = 500;
  bool keep_points = false;        // keep every fix's north/east error
};

struct StepResult {
  int n_fixes = 0;
  int n_failed = 0;              // images whose solve failed, and geometries with < 3 stars
  double mean_stars = 0.0;
  double heading_rad = 0.0;      // of the step's first geometry
  double tilt_rad = 0.0;
  Mat2 pred_cov_m2 = Mat2::Zero();  // mean predicted north/east covariance
  Mat2 emp_cov_m2 = Mat2::Zero();   // mean of e e^T, e the north/east error from the truth
  Vec2 mean_error_m = Vec2::Zero();
  double star_m2_per_arcsec2 = 0.0;  // means over the step's geometries
  double incl_m2_per_arcsec2 = 0.0;
  std::vector<Vec2> points_m;    // north/east errors when keep_points
};

// Runs every step on config.threads threads; results are identical for any thread count (each
// step has its own random stream from the seed and its index). With a non-empty `pool`, every
// step uses all of its geometries instead of drawing its own. `progress(done, total)` (fixes) is
// called on the calling thread about ten times a second.
std::vector<StepResult> run_sweep(const SkySource& sky, const SweepConfig& config,
                                  const OrientationSpec& orientation, std::span<const StepSpec> steps,
                                  std::span<const Geometry> pool,
                                  const std::function<void(long, long)>& progress);

// Equivalent ground distance of an angle at the site (Gaussian mean radius), and back.
double noise_m_from_rad(const SweepConfig& config, double angle_rad);
double noise_rad_from_m(const SweepConfig& config, double distance_m);

}  // namespace dss::sim
