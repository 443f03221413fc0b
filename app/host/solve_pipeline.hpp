#pragma once
// From log frames and the configuration to a fix (host side): the frames are fed to the fix
// pipeline the firmware runs (lib/fix/fix_pipeline.hpp); what the host adds plugs into it: the
// star lookup (records with ra/dec, the host catalog by id, identification from q_si at the
// apparent place), the 2000A nutation, the leap-second table, frames of any number, and the
// heading from q_si.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "astro/apparent_place.hpp"
#include "fix/fix_pipeline.hpp"
#include "host/config.hpp"
#include "host/fix_record.hpp"
#include "host/observation_log.hpp"

namespace dss::host {

// Looks a star up by its record (id, and the attitude-based guess when q_si is known).
// Returns the catalog place, or nullopt when the star cannot be identified.
struct StarLookupQuery {
  const StarRecord* record = nullptr;
  // C_SI^T s~_S with refraction and aberration removed (an ICRS direction) when q_si is given.
  std::optional<Vec3> s_inertial_approx;
};
using StarLookup = std::function<std::optional<astro::StarPlace>(const StarLookupQuery&)>;

// A deflection of the vertical evaluated at a fix (the body's gravity model, docs/gravity.md):
// xi, eta and the model's uncertainty on the ground, which enters the fix's covariance.
struct DeflectionAtFix {
  double xi_rad = 0.0, eta_rad = 0.0;
  double sigma_north_m = 0.0, sigma_east_m = 0.0;
};
// At the fix's latitude (the body's convention), longitude, height and time.
using DeflectionAtSite = std::function<DeflectionAtFix(double lat_rad, double lon_rad, double h_m,
                                                       const astro::UtcTime& t)>;

struct PipelineOptions {
  astro::NutationFn nutation = &astro::nutation_iau2000b;
  bool unit_norm = false;        // exact unit-norm solve instead of eq. 25
  bool diurnal_iteration = true; // the diurnal aberration at the solved position
  double fast_path_max_s = 60.0; // frames within this of the last full reduction: fast path
  StarLookup lookup;             // catalog; empty = records must carry ra/dec
  double h_m = 0.0;              // observer height for the diurnal aberration
  // Leap seconds (TAI - UTC); nullptr = the built-in table.
  const astro::LeapSecondTable* leap_seconds = nullptr;
  // "deflection": {"source": "model"}: evaluated at each solved fix (iterated to its position);
  // empty: the configuration's fixed xi, eta.
  DeflectionAtSite deflection_model;
};

struct PipelineCounters {
  int stars_used = 0;
  int stars_unidentified = 0;  // no ra/dec and no catalog match
};

// The pipeline configuration of a configuration file and the options (the firmware builds the
// same from its settings: firmware/fix_engine.hpp).
fix::PipelineConfig pipeline_config(const Config& config, const PipelineOptions& options);

// One pipeline for a whole log, as the firmware keeps one: the astronomy's fast path and the
// observer position carry from one solve to the next.
class SolveSession {
 public:
  SolveSession(const Config& config, const PipelineOptions& options);
  // One fix (valid or not) for N frames.
  FixRecord solve(std::span<const ObservationFrame* const> frames, PipelineCounters* counters = nullptr);
  const fix::FixPipeline& pipeline() const { return pipeline_; }

 private:
  void apply_deflection_model(fix::Fix& f);
  bool feed(const ObservationFrame& f, int pool_frames, PipelineCounters& counters,
            std::optional<Mat3>& c_fs, std::string& error);
  Config config_;
  PipelineOptions options_;
  fix::FixPipeline pipeline_;
  bool configured_ = false;
};

// A fresh session for one solve.
FixRecord solve_frames(std::span<const ObservationFrame* const> frames, const Config& config,
                       const PipelineOptions& options, PipelineCounters* counters = nullptr);

}  // namespace dss::host
