#pragma once
// The readable calibration report: each parameter with its start, fit, 1-sigma uncertainty and
// observability, the metrics before and after, the correlation matrix, the singular values
// and the warnings.
#include <string>

#include "calib/calibrate.hpp"

namespace dss::calib {

std::string format_report(const CalibrationResult& r);

}  // namespace dss::calib
