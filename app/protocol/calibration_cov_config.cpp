#include "protocol/calibration_cov_config.hpp"

namespace dss::protocol {

static_assert(kCovParams == kCalibrationParams, "the factor's rows are the pipeline's parameters");

CalibrationCovariance calibration_cov_of(const CalibrationCovSettings& s) {
  CalibrationCovariance c;
  if (s.present == 0) return c;
  c.present = true;
  for (int i = 0; i < kCovParams; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = 0.0;
      for (int k = 0; k <= j; ++k)
        sum += static_cast<double>(s.factor[cov_factor_index(i, k)]) *
               static_cast<double>(s.factor[cov_factor_index(j, k)]);
      c.p(i, j) = sum;
      c.p(j, i) = sum;
    }
  }
  return c;
}

}  // namespace dss::protocol
