#pragma once
// The inclinometer model run backwards, for simulators: the raw angles theta~ that the
// firmware's correction chain (docs/conventions.md: theta~ -> theta^ (eq. 56) -> n(theta^) (eq. 7) ->
// n^ = C(r) n (eq. 53) -> g_A (eq. 6)) turns back into a given true g_A at temperature T.
// Newton's method on the two angles, started from the uncalibrated inverse (eq. 8).
#include "core/inclinometer_model.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss::sim {

// On success `out` holds theta~_x, theta~_y and temp_c, and gravity_a_from_reading(out, cal)
// returns g_a to better than 1e-12 rad. Fails (out untouched) on a non-unit or non-finite g_a,
// a degenerate calibration (scale 0), or when the chain cannot reach g_a within the model's
// angle range.
Status raw_reading_for_gravity(const Vec3& g_a, double temp_c, const InclinometerCalibration& cal,
                               InclinometerReading& out);

}  // namespace dss::sim
