// libFuzzer target: the host's input readers (host/validated_json, host/input_fields) and one
// solve. The input is a configuration, a NUL byte, then log lines. Invariants: nothing throws
// out of the readers, and a fix reported valid comes only from inputs inside the field table
// (checked here against the table itself, not by the parser's own code path) and is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "host/config.hpp"
#include "host/input_fields.hpp"
#include "host/observation_log.hpp"
#include "host/solve_pipeline.hpp"

using namespace dss;
using namespace dss::host;

namespace {

bool inside(InputFile file, const char* path, double v) {
  const InputField* f = find_input_field(file, path);
  if (!f) std::abort();  // the table lost a field the log format has
  return std::isfinite(v) && v >= f->lo && v <= f->hi;
}

bool inside(InputFile file, const char* path, const std::optional<double>& v) {
  return !v || inside(file, path, *v);
}

bool frame_inside_table(const ObservationFrame& f) {
  const astro::LeapSecondTable& table = astro::LeapSecondTable::builtin();
  if (!time_span_error(f.utc, table).empty()) return false;
  for (const StarRecord& s : f.stars) {
    if (!inside(InputFile::kLog, "stars[].ra", s.ra_deg) || !inside(InputFile::kLog, "stars[].dec", s.dec_deg) ||
        !inside(InputFile::kLog, "stars[].pmra", s.pmra_mas_per_yr) ||
        !inside(InputFile::kLog, "stars[].pmdec", s.pmdec_mas_per_yr) ||
        !inside(InputFile::kLog, "stars[].plx", s.plx_mas) || !inside(InputFile::kLog, "stars[].mag", s.mag) ||
        std::fabs(s.v_s.norm() - 1.0) > 1e-9)
      return false;
  }
  if (f.incl && (!inside(InputFile::kLog, "incl.x_deg", f.incl->x_deg) ||
                 !inside(InputFile::kLog, "incl.y_deg", f.incl->y_deg) ||
                 !inside(InputFile::kLog, "incl.temp_c", f.incl->temp_c)))
    return false;
  return true;
}

bool config_inside_table(const Config& c) {
  const double as = kRadPerArcsec;
  return inside(InputFile::kConfig, "deflection.xi_arcsec", c.xi_arcsec) &&
         inside(InputFile::kConfig, "deflection.eta_arcsec", c.eta_arcsec) &&
         inside(InputFile::kConfig, "noise.sigma_star_arcsec", c.noise.sigma_star_rad / as) &&
         inside(InputFile::kConfig, "noise.sigma_incl_arcsec", c.noise.sigma_incl_rad / as) &&
         inside(InputFile::kConfig, "eop.dut1_s", c.eop.dut1_s) &&
         inside(InputFile::kConfig, "atmosphere.pressure_hpa", c.atmosphere.pressure_hpa) &&
         inside(InputFile::kConfig, "calibration.T_cal_c", c.incl.t_cal_c) &&
         inside(InputFile::kConfig, "calibration.dt_s", c.dt_s);
}

void check_fix(const FixRecord& fix, const ObservationFrame& f, const Config& c) {
  if (!fix.valid) return;
  if (!frame_inside_table(f) || !config_inside_table(c)) std::abort();
  if (!std::isfinite(fix.lat_deg) || std::fabs(fix.lat_deg) > 90.0 || !std::isfinite(fix.lon_deg) ||
      std::fabs(fix.lon_deg) > 360.0 || !(fix.sigma_geo_m > 0.0) || !std::isfinite(fix.sigma_geo_m))
    std::abort();
  (void)to_json_line(fix);  // must not throw whatever the inputs quoted
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  const std::string_view config_text = nul == std::string_view::npos ? std::string_view{} : all.substr(0, nul);
  std::string_view log = nul == std::string_view::npos ? all : all.substr(nul + 1);

  Config config;
  if (!config_text.empty()) {
    const ConfigParseResult r = parse_config(config_text, config);
    if (r.ok != r.error.empty()) std::abort();
    if (!r.ok) config = Config{};
  }
  int line_number = 0;
  int solved = 0;
  while (!log.empty()) {
    const std::size_t nl = log.find('\n');
    const std::string_view line = log.substr(0, nl);
    log = nl == std::string_view::npos ? std::string_view{} : log.substr(nl + 1);
    const LogLineResult r = parse_observation_line(line, ++line_number);
    if (r.frame.has_value() == !r.error.empty()) std::abort();
    if (!r.frame || solved >= 2) continue;
    ++solved;  // solves cost far more than parses: at most two an input
    const ObservationFrame* frames[] = {&*r.frame};
    PipelineOptions options;
    const FixRecord fix = solve_frames(frames, config, options, nullptr);
    check_fix(fix, *r.frame, config);
  }
  return 0;
}
