#pragma once
// The integrity settings (SET_INTEGRITY, the configuration's "integrity" and
// noise.sigma_floor_arcsec; docs/integrity.md) into the fix pipeline's configuration: one mapping
// that the firmware's fix engine and the host's `dss solve` both use.
#include "fix/fix_pipeline.hpp"
#include "protocol/settings.hpp"

namespace dss::protocol {

// Sets p.integrity, p.incl_checks and p.noise.sigma_floor_rad from s; leaves the rest of p.
void apply_integrity_settings(const IntegritySettings& s, fix::PipelineConfig& p);

}  // namespace dss::protocol
