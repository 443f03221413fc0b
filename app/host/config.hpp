#pragma once
// The configuration file of docs/file-formats.md: one JSON object, every field optional with the
// defaults shown there. The parser works on text (no I/O); load_config_file reads a file.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "astro/body.hpp"
#include "astro/earth_orientation.hpp"
#include "astro/refraction.hpp"
#include "core/calibration_covariance.hpp"
#include "core/covariance.hpp"
#include "core/inclinometer_model.hpp"
#include "core/types.hpp"
#include "protocol/settings.hpp"

namespace dss::host {

struct Config {
  Mat3 c_sa = Mat3::Identity();  // F_A -> F_S ("c_sa" is row-major in the file)
  double xi_arcsec = 0.0;        // deflection of the vertical, north
  double eta_arcsec = 0.0;       //   and east
  // "deflection": {"source": "model"}: the body's gravity model at each fix instead (docs/gravity.md)
  bool deflection_from_model = false;
  InclinometerCalibration incl;  // calibration r_x, r_y, S, K_S, K_Z, T_cal_c
  double dt_s = 0.0;             // calibration timing offset (true - stamped)
  double dphi_rad = 0.0;         // calibration latitude bias (reported = solved + dphi)
  // "calibration_cov" (docs/file-formats.md): the calibration's covariance, which fixes add.
  CalibrationCovariance calibration_cov;
  astro::EarthOrientationParams eop;
  astro::Atmosphere atmosphere;
  NoiseModel noise;              // sigma_star / sigma_incl / sigma_floor (arcsec in the file)
  // "integrity" (docs/integrity.md) with the firmware's field list and ranges; its
  // sigma_floor_arcsec is the file's noise.sigma_floor_arcsec (also in `noise`).
  protocol::IntegritySettings integrity;
  std::string body = "earth";    // docs/bodies.md: "earth", "mars" or "moon"
  astro::BodyId body_id = astro::BodyId::kEarth;
  bool body_in_file = false;     // the file named the body (a --body must then agree)
  // Observer height above the body's reference surface (m): the diurnal aberration and, on
  // Mars, the planetocentric latitude. Absent: the tools' --height-m (default 0).
  std::optional<double> height_m;
};

struct ConfigParseResult {
  bool ok = false;
  std::string error;                  // "config: line N: <what>" when !ok
  std::vector<std::string> warnings;  // unknown top-level keys (allowed, for newer files)
};

// Whether the calibration must lie within the firmware's ranges (protocol/settings.hpp). Only a
// test of the firmware's own refusal (dss upload-calibration --no-local-check) turns it off.
enum class CalibrationRanges : std::uint8_t { kFirmware, kUnchecked };

// Parses the JSON text with the field table of host/input_fields.hpp: a field of the wrong type
// or size, a value outside its range (the firmware's, for the fields the firmware holds), an
// unknown key inside a known object, a duplicate key, an unsupported body or refraction model, an
// atmosphere on an airless body is an error naming the line and field. Unknown top-level keys are warnings (files may carry more,
// e.g. dss calibrate's result). `out` is written only on success.
ConfigParseResult parse_config(std::string_view text, Config& out,
                               CalibrationRanges ranges = CalibrationRanges::kFirmware);

// Reads and parses a file; the error names the file.
ConfigParseResult load_config_file(const std::string& path, Config& out,
                                   CalibrationRanges ranges = CalibrationRanges::kFirmware);

}  // namespace dss::host
