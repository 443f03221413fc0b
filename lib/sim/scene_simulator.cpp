#include "sim/scene_simulator.hpp"

#include <array>
#include <cmath>

#include "catalog/catalog.hpp"
#include "core/frames.hpp"
#include "sim/inclinometer_inverse.hpp"
#include "sim/synthetic_frame.hpp"

namespace dss::sim {

namespace {
constexpr double kMasPerRad = kArcsecPerRad * 1000.0;
// Candidates asked of the sky beyond max_stars: a few may leave the detector once aberration
// and refraction move them (the sky source works with J2000 directions).
constexpr int kSpareCandidates = 8;
}  // namespace

Vec3 perturb_unit(const Vec3& v, double sigma_rad, Xoshiro256pp& rng) {
  if (!(sigma_rad > 0.0)) return v;
  const NormalZiggurat& n01 = standard_normal();
  const Vec3 helper = std::fabs(v.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 a = v.cross(helper).normalized();
  const Vec3 b = v.cross(a);
  const double na = sigma_rad * n01(rng);
  const double nb = sigma_rad * n01(rng);
  return (v + na * a + nb * b).normalized();
}

SceneSimulator::SceneSimulator(const SceneConfig& config, const SkySource& sky)
    : config_(config), sky_(sky) {}

Status SceneSimulator::frame(const astro::UtcTime& t_stamp, double elapsed_s,
                             const PlannedOrientation& o, int orientation_index,
                             Xoshiro256pp& rng, SimulatedFrame& out) const {
  const SceneConfig& c = config_;
  if (!std::isfinite(o.heading_rad) || !std::isfinite(o.tilt.beta_rad) ||
      !std::isfinite(o.tilt.gamma_rad) || !std::isfinite(elapsed_s)) {
    return Status::kInvalidInput;
  }
  // Every time-dependent quantity at the true time (docs/conventions.md, eq. 54).
  astro::UtcTime t_true;
  if (astro::utc_plus_seconds(t_stamp, c.calibration.dt_s, t_true) != Status::kOk) {
    return Status::kInvalidInput;
  }
  astro::ApparentPlace ap;
  astro::ApparentPlaceOptions options;
  options.body = c.body;
  astro::Atmosphere atmosphere = c.atmosphere;
  if (!astro::atmosphere_on_body(astro::body(c.body), atmosphere) ||
      ap.prepare(t_true, c.eop, c.lat_rad, c.lon_rad, c.h_m, options) != Status::kOk) {
    return Status::kInvalidInput;
  }
  // The solver's latitude is the reported one less dphi: the sky is laid out for it.
  SyntheticScene scene;
  scene.lat_rad = c.lat_rad - c.calibration.dphi_rad;
  scene.lon_rad = c.lon_rad;
  scene.heading_rad = o.heading_rad;
  scene.beta_rad = o.tilt.beta_rad;
  scene.gamma_rad = o.tilt.gamma_rad;
  scene.c_sa = c.c_sa;
  const Mat3 c_fs = scene_c_fs(scene);
  const Mat3 c_sf = c_fs.transpose();
  const Mat3 c_si = c_sf * ap.c_fi();
  const Vec3 g_f = gravity_f_from_lat_lon(scene.lat_rad, scene.lon_rad);
  const Vec3 g_s = c_sf * g_f;
  const Vec3 g_a = c.c_sa.transpose() * g_s;

  SimulatedFrame f;
  f.t_stamp = t_stamp;
  f.orientation = orientation_index;
  f.g_f_true = g_f;
  f.g_a_true = g_a;
  f.q_si = Quat(c_si).normalized();

  std::array<FieldStar, kMaxStars + kSpareCandidates> candidates;
  const int want = std::min(c.max_stars, kMaxStars);
  const int n = sky_.brightest_in_field(
      c_si, c.camera, c.mag_limit,
      std::span<FieldStar>(candidates.data(), static_cast<std::size_t>(want + kSpareCandidates)));
  const astro::Refraction refraction(atmosphere);
  for (int i = 0; i < n && static_cast<int>(f.stars.size()) < want; ++i) {
    catalog::CatalogEntry e{};
    if (!catalog::find_by_id(candidates[static_cast<std::size_t>(i)].id, e)) continue;
    astro::StarPlace place;
    place.ra_rad = e.ra_rad;
    place.dec_rad = e.dec_rad;
    place.pmra_rad_per_yr = e.pmra_rad_per_yr;
    place.pmdec_rad_per_yr = e.pmdec_rad_per_yr;
    place.parallax_rad = e.parallax_rad;
    Vec3 s_s = c_sf * ap.star_f(place);
    if (refraction.active()) s_s = refraction.add(s_s, -g_s);
    if (!c.camera.in_field(s_s)) continue;
    SimulatedStar star;
    star.id = e.id;
    star.v_s = perturb_unit(s_s.normalized(), c.sigma_star_rad, rng);
    star.ra_deg = e.ra_rad * kDegPerRad;
    star.dec_deg = e.dec_rad * kDegPerRad;
    star.pmra_mas_per_yr = e.pmra_rad_per_yr * kMasPerRad;
    star.pmdec_mas_per_yr = e.pmdec_rad_per_yr * kMasPerRad;
    star.plx_mas = e.parallax_rad * kMasPerRad;
    // The catalog holds V to 0.01 mag as a float: write it as that decimal, not the float's tail.
    star.mag = std::round(static_cast<double>(e.v_mag) * 100.0) / 100.0;
    f.stars.push_back(star);
  }
  if (f.stars.size() < 3) return Status::kTooFewStars;

  const double temp_c = c.temp_start_c + c.temp_drift_c_per_s * elapsed_s;
  InclinometerReading raw;
  const Status inv = raw_reading_for_gravity(g_a, temp_c, c.calibration.incl, raw);
  if (inv != Status::kOk) return inv;
  const NormalZiggurat& n01 = standard_normal();
  raw.x_rad += c.sigma_incl_rad * n01(rng);
  raw.y_rad += c.sigma_incl_rad * n01(rng);
  f.incl = raw;
  out = std::move(f);
  return Status::kOk;
}

}  // namespace dss::sim
