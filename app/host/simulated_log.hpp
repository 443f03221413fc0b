#pragma once
// `dss simulate`'s outputs in the project's file formats: a simulated frame as one observation
// log line (docs/file-formats.md, exactly its field names) and the truth file
// {"lat_deg", "lon_deg", "h_m", "calibration"} (calibration with the configuration's field names).
#include <nlohmann/json.hpp>

#include "sim/scene_simulator.hpp"

namespace dss::host {

// One log line's object. ids_only leaves out ra/dec/pmra/pmdec/plx (the reader then looks the
// star up by id in the built-in catalog).
nlohmann::ordered_json simulated_frame_json(const sim::SimulatedFrame& frame, bool ids_only);

// The configuration's "calibration" object for these parameters.
nlohmann::ordered_json calibration_json(const sim::SextantCalibration& calibration);

nlohmann::ordered_json truth_json(double lat_deg, double lon_deg, double h_m,
                                  const sim::SextantCalibration& calibration);

}  // namespace dss::host
