#pragma once
// From log frames and the configuration to a fix (host side):
//   measured apparent vectors -> refraction removed about the measured vertical
//   -> s~_S; catalog (or record) stars -> ApparentPlace at t_stamped + dt -> s_F;
//   inclinometer reading -> calibration (gravity_a_from_reading) -> C_SA -> g~_S;
//   solve + covariance; diurnal aberration iterated once with the solved position;
//   then the deflection of the vertical (astronomic -> geodetic) and the latitude bias dphi.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "astro/apparent_place.hpp"
#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/star_batch.hpp"
#include "host/config.hpp"
#include "host/fix_record.hpp"
#include "host/observation_log.hpp"

namespace dss::host {

// Looks a star up by its record (id, and the attitude-based guess when q_si is known).
// Returns the catalog place, or nullopt when the star cannot be identified.
struct StarLookupQuery {
  const StarRecord* record = nullptr;
  std::optional<Vec3> s_inertial_approx;  // C_SI^T v_s when q_si is given
};
using StarLookup = std::function<std::optional<astro::StarPlace>(const StarLookupQuery&)>;

struct PipelineOptions {
  astro::NutationFn nutation = &astro::nutation_iau2000b;
  bool unit_norm = false;        // exact unit-norm solve instead of eq. 25
  bool diurnal_iteration = true; // redo with the solved position (diurnal aberration)
  double fast_path_max_s = 60.0; // frames within this of the first use the fast Earth rotation
  StarLookup lookup;             // catalog; empty = records must carry ra/dec
  double h_m = 0.0;              // observer height for the diurnal aberration
  // Pools with more stars than this (or than kMaxStars, or more than kMaxFrames frames) are
  // solved by host-side accumulation of the same sums (eq. 25 and the covariance) instead of
  // a StarBatch; the unit-norm option then does not apply.
  int max_batch_stars = kMaxStars;
};

struct PipelineCounters {
  int stars_used = 0;
  int stars_unidentified = 0;  // no ra/dec and no catalog match
};

// The batch for N frames (one solve) at an approximate observer position. `apparent` gets
// the epoch context of the first frame. Fails (with a message) when a frame lacks what a
// solve needs.
struct BatchBuild {
  StarBatch batch;
  double mean_t_offset_s = 0.0;  // mean of the frames' times relative to the first (SI s)
  std::optional<Mat3> c_fs_first;  // C_FS of frame 0 when its q_si is given (for heading)
  Vec3 g_a_first = Vec3::Zero();
  PipelineCounters counters;
};
bool build_star_batch(std::span<const ObservationFrame* const> frames, const Config& config,
                      const PipelineOptions& options, double approx_lat_rad,
                      double approx_lon_rad, BatchBuild& out, std::string& error);

// The same with the diurnal aberration switched (the first pass of solve_frames runs without
// it, for a geocentric observer).
bool build_star_batch_with(std::span<const ObservationFrame* const> frames, const Config& config,
                           const PipelineOptions& options, double approx_lat_rad,
                           double approx_lon_rad, bool diurnal, BatchBuild& out,
                           std::string& error);

// The whole pipeline: one fix (valid or not) for N frames.
FixRecord solve_frames(std::span<const ObservationFrame* const> frames, const Config& config,
                       const PipelineOptions& options, PipelineCounters* counters = nullptr);

}  // namespace dss::host
