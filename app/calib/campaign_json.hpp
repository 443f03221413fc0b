#pragma once
// A prepared campaign as JSON, for peer checks of the fit outside this program (the scipy
// comparison in scripts/): the site, C_SA, the noise, the starting calibration, the mask, and
// every frame's raw reading, CIP axis and inlier stars (s~_S and s_F at the stamp).
#include <nlohmann/json.hpp>

#include "calib/calibrate.hpp"

namespace dss::calib {

nlohmann::ordered_json campaign_to_json(const Campaign& c, const CalibrationParams& start,
                                        const ParamMask& fit,
                                        const std::vector<std::vector<bool>>& inlier = {});

}  // namespace dss::calib
