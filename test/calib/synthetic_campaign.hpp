#pragma once
// Synthetic calibration campaigns for the tests: the paper's two mechanizations (§4.4 strapdown:
// four headings x (level and four 10-degree tilts); §4.5 articulate: six headings held level
// within 0.02 deg), made straight from the measurement model with injected calibration errors,
// a timing offset, a latitude bias, temperature drift and the sensors' noise. The raw
// inclinometer angles are found by inverting the calibration chain (eq. 56, 53, 7) so that the
// core's forward model with the injected parameters gives back the true gravity exactly.
#include <functional>
#include <random>

#include "calib/campaign.hpp"
#include "calib/parameters.hpp"

namespace dss::calib::synth {

enum class Plan { kStrapdown, kArticulate };

struct CampaignSpec {
  Plan plan = Plan::kStrapdown;
  double lat_deg = 43.6577;
  double lon_deg = -79.3788;
  int frames_per_orientation = 5;
  int stars_per_frame = 10;
  double sigma_star_arcsec = 7.2;
  double sigma_incl_arcsec = 3.6;
  double tilt_deg = 10.0;          // strapdown tilt
  // Direction of the first strapdown tilt from the inclinometer's x axis. 45 deg tilts both
  // sub-sensors at once; 0 tilts one at a time, which leaves r_x2 and r_y1 (whose effect is of
  // the order theta_x theta_y) nearly unobservable.
  double tilt_azimuth_deg = 45.0;
  double heading_offset_deg = 0.0;  // added to every heading (hold-out campaigns)
  double level_within_deg = 0.02;  // articulate: |tilt| bound per axis
  double temp_start_c = 19.0;
  double temp_drift_c = 2.0;       // linear drift over the campaign
  double temp_wander_c = 0.5;      // a slow sinusoid on top
  double frame_interval_s = 1.0;
  double orientation_interval_s = 60.0;
  Vec3 cip_f = Vec3(2e-6, -1.5e-6, 1.0).normalized();
  CalibrationParams truth;         // the injected calibration
  // Unmodelled inclinometer error added to the physical angles (rad -> rad), if set.
  std::function<void(double& theta_x_rad, double& theta_y_rad)> nonlinearity;
  int outlier_stars = 0;           // stars replaced by a random wrong direction (~1 deg off)
};

// A calibration with errors of the paper's size (r ~ 0.05 deg, dt 0.3 s, dphi 1", S 1e-3,
// K_S 3e-4 per degC, K_Z 0.002 deg per degC).
CalibrationParams typical_errors();

Campaign make_campaign(const CampaignSpec& spec, std::mt19937_64& rng);

// Raw readings (theta~_x, theta~_y) that the calibration `p` maps to `g_a` at `temp_c`.
void raw_angles_for(const Vec3& g_a, const CalibrationParams& p, double temp_c,
                    double& theta_x_raw_rad, double& theta_y_raw_rad);

}  // namespace dss::calib::synth
