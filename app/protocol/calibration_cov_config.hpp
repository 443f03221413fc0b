#pragma once
// The covariance setting (SET_CALIBRATION_COV's factor L) into the fix pipeline's
// configuration as P_c = L L^T (docs/calibration.md, "Calibration uncertainty in fixes"): the
// firmware's one mapping; the host gives the pipeline the configuration's matrix directly.
#include "fix/fix_pipeline.hpp"
#include "protocol/settings.hpp"

namespace dss::protocol {

// P_c = L L^T in double, exactly symmetric (each pair computed once); absent when not present.
CalibrationCovariance calibration_cov_of(const CalibrationCovSettings& s);

}  // namespace dss::protocol
