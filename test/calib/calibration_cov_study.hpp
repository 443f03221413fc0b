#pragma once
// Monte Carlo over calibration campaigns (docs/calibration.md, "Calibration uncertainty in
// fixes"): for each campaign (its own seed, its own noise, held dt and dphi drawn from their
// priors), fit the calibration, then make pooled fixes at new orientations and temperatures with
// the FITTED calibration through the flight pipeline, once with the fit's calibration_cov and
// once without, and compare their error about the true site with the sigma_geo they report.
#include <cstdint>

#include "calib/calibrate.hpp"
#include "synthetic_campaign.hpp"

namespace dss::calib::study {

struct StudyOptions {
  int campaigns = 40;
  int frames_per_orientation = 5;  // of the strapdown campaign (20 orientations)
  bool fit_site = false;           // the free-site fit (no truth) instead of the known site
  int fixes_per_campaign = 4;
  int frames_per_fix = 8;          // one pool: the calibration error does not average down in it
  double dt_sigma_s = 0.02;        // held dt's prior (its true value is drawn from it)
  double dphi_sigma_arcsec = 0.2;  // held dphi's prior
  std::uint64_t seed = 1;
};

struct StudyResult {
  int campaigns = 0, fixes = 0;
  double rms_error_m = 0.0;          // sqrt(mean |error|^2) about the true site
  double rms_sigma_with_m = 0.0;     // sqrt(mean sigma_geo^2), with the calibration term
  double rms_sigma_without_m = 0.0;  // noise only
  double ratio_with = 0.0;           // rms_error / rms_sigma_with: ~1
  double ratio_without = 0.0;
  double seconds = 0.0;
};

// False with a reason when a campaign cannot be fitted or a fix fails.
bool run_study(const StudyOptions& options, StudyResult& out, std::string& error);

}  // namespace dss::calib::study
