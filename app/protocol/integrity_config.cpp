#include "protocol/integrity_config.hpp"

#include "core/types.hpp"

namespace dss::protocol {

void apply_integrity_settings(const IntegritySettings& s, fix::PipelineConfig& p) {
  p.integrity.p_false_alarm = s.p_false_alarm;
  p.integrity.integrity_risk = s.integrity_risk;
  p.integrity.p_fault_per_star = s.p_fault_per_star;
  p.integrity.max_excluded = s.max_excluded;
  p.incl_checks.temp_min_c = s.incl_temp_min_c;
  p.incl_checks.temp_max_c = s.incl_temp_max_c;
  p.incl_checks.frozen_frames = s.incl_frozen_frames;
  p.noise.sigma_floor_rad = s.sigma_floor_arcsec * kRadPerArcsec;
}

}  // namespace dss::protocol
