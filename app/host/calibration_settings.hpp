#pragma once
// The configuration's calibration as the firmware's SET_CALIBRATION group, its field names, and
// the firmware's ranges applied on the host: a calibration the firmware would refuse is refused
// by every host tool too, with the field named, instead of failing later inside a solver.
#include <string>

#include "host/config.hpp"
#include "protocol/settings.hpp"

namespace dss::host {

protocol::CalibrationSettings calibration_settings(const Config& c);

// "r_x[0]" ... "T_cal_c": field i of the group, in wire order (the NAK's field index); "?" beyond.
const char* calibration_field_name(int i);

// Empty when every field is finite and within the firmware's range (protocol/settings.hpp), else
// e.g. "calibration.T_cal_c = 1e+308 is outside the firmware's range [-60, 85]".
std::string calibration_range_error(const protocol::CalibrationSettings& s);

// Empty when `p` is a usable calibration covariance (docs/file-formats.md, "calibration_cov"):
// finite, each variance within its parameter's firmware half-range squared (a unit slip such as
// arcsec for rad shows), symmetric, correlations within 1, positive semi-definite. Else the
// first defect, naming the parameters.
std::string calibration_cov_error(const CalibrationCovMatrix& p);

// A usable covariance (calibration_cov_error empty) as the firmware's setting: its lower
// triangular factor L, P = L L^T, rounded to float (SET_CALIBRATION_COV). The factor is that of
// the correlation matrix scaled back by the standard deviations, so that parameters of very
// different units lose nothing to each other; a parameter of variance 0 (held without a prior)
// gets a zero row. Empty when L L^T, as the firmware computes it (calibration_cov_config.hpp),
// matches P to 1e-6 of sqrt(P_ii P_jj) in every entry; `max_error` is that worst relative error.
std::string calibration_cov_factor(const CalibrationCovMatrix& p, protocol::CalibrationCovSettings& out,
                                   double& max_error);

}  // namespace dss::host
