#pragma once
// The forward model of the sextant for simulated observation logs (docs/conventions.md, docs/file-formats.md): a site, a
// UTC time, an orientation, the catalog through the pinhole camera, and what the two sensors
// would report, with the calibration errors applied in the inverse direction (a correct
// calibration in the firmware undoes them):
//   true time = stamped + dt; gravity g_F at (lat - dphi, lon) (reported lat = solved + dphi);
//   C_FS from the heading and tilt; apparent (aberrated, deflected) star directions in F_F at
//   the true time; s_S = C_SF s_F; refraction added about the true local vertical; star noise;
//   g_A = C_AS g_S turned into raw inclinometer angles by the inverse of the correction chain at
//   the frame's temperature; inclinometer noise on the raw angles; q_si = the true C_SI.
// Host only: links the catalog and the astronomy.
#include <cstdint>
#include <vector>

#include "astro/apparent_place.hpp"
#include "astro/refraction.hpp"
#include "core/defaults.hpp"
#include "core/inclinometer_model.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "sim/orientation_plan.hpp"
#include "sim/pinhole_camera.hpp"
#include "sim/random.hpp"
#include "sim/sky_source.hpp"

namespace dss::sim {

// Table 1's 14 parameters as docs/conventions.md defines them.
struct SextantCalibration {
  InclinometerCalibration incl;  // r_x (3), r_y (3), S (2), K_S (2), K_Z (2), T_cal
  double dt_s = 0.0;             // true observation time - stamped time
  double dphi_rad = 0.0;         // reported latitude = solved latitude + dphi
};

struct SceneConfig {
  astro::BodyId body = astro::BodyId::kEarth;           // docs/bodies.md
  // Geodetic (planetographic: of the ellipsoid normal) site on the body's reference surface.
  double lat_rad = defaults::kSiteLatDeg * kRadPerDeg;
  double lon_rad = defaults::kSiteLonDeg * kRadPerDeg;
  double h_m = defaults::kSiteHeightM;
  Mat3 c_sa = Mat3::Identity();           // F_A -> F_S
  SextantCalibration calibration;         // the errors the firmware's calibration must undo
  PinholeCamera camera;
  double mag_limit = 9.0;
  int max_stars = 10;
  double sigma_star_rad = 0.0;            // per axis, on every star direction
  double sigma_incl_rad = 0.0;            // per axis, on the raw angles
  astro::Atmosphere atmosphere;           // pressure 0: no refraction; on Mars the CO2 model
  astro::EarthOrientationParams eop;
  double temp_start_c = 20.0;             // inclinometer temperature at the first frame
  double temp_drift_c_per_s = 0.0;        // and its linear drift
};

struct SimulatedStar {
  std::uint32_t id = 0;
  Vec3 v_s = Vec3::UnitZ();  // measured apparent unit vector in F_S
  double ra_deg = 0.0, dec_deg = 0.0;                 // catalog: ICRS, J2000
  double pmra_mas_per_yr = 0.0, pmdec_mas_per_yr = 0.0;
  double plx_mas = 0.0;
  double mag = 0.0;
};

struct SimulatedFrame {
  astro::UtcTime t_stamp;
  std::vector<SimulatedStar> stars;
  InclinometerReading incl;  // raw angles theta~ and temperature
  Quat q_si = Quat::Identity();  // the true C_SI
  int orientation = 0;
  // Truth, for tests and diagnostics.
  Vec3 g_f_true = Vec3::Zero();
  Vec3 g_a_true = Vec3::Zero();
};

class SceneSimulator {
 public:
  // `sky` picks the candidate stars (brightest first); it must hold catalog ids.
  SceneSimulator(const SceneConfig& config, const SkySource& sky);

  // One frame stamped t_stamp, `elapsed_s` after the first (for the temperature drift). On
  // failure `out` is untouched: kInvalidInput for a bad time or orientation, kNoConvergence if
  // the inclinometer inverse fails, kTooFewStars when fewer than 3 stars are in the field.
  Status frame(const astro::UtcTime& t_stamp, double elapsed_s, const PlannedOrientation& o,
               int orientation_index, Xoshiro256pp& rng, SimulatedFrame& out) const;

  const SceneConfig& config() const { return config_; }

 private:
  SceneConfig config_;
  const SkySource& sky_;
};

// Tangent-plane noise of sigma per axis on a unit vector (isotropic), with the shared normals.
Vec3 perturb_unit(const Vec3& v, double sigma_rad, Xoshiro256pp& rng);

}  // namespace dss::sim
