#pragma once
// From one paired measurement (a tracker result and the inclinometer sample nearest in time) to
// a FIX: calibration of the inclinometer (eq. 56, 7, 53, 6), C_SA, the catalog stars' apparent
// places at the stamped time + δt (full reduction, then the Earth-rotation fast path for nearby
// epochs), refraction removed about the measured vertical, the solve (eq. 25 or 17-22), outlier
// rejection (residual against its predicted noise, worst star first, re-solve), the covariance
// (eq. 46-52), the deflection of the vertical and δφ; optional pooling of N frames (disjoint
// blocks or a sliding window). Allocation-free, bounded work per frame.
#include <array>
#include <cstdint>

#include "astro/apparent_place.hpp"
#include "astro/refraction.hpp"
#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/inclinometer_model.hpp"
#include "core/star_batch.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::firmware {

// SET_BATCH accepts no pool the engine cannot hold, and every pooled frame keeps enough star rows
// for a solve of its own (per_frame_ = kMaxStars / pool size).
static_assert(protocol::kMaxFramesPerFix == kMaxFrames);
static_assert(kMaxStars / kMaxFrames >= 3);


struct InclinometerSample {
  std::uint64_t t_mono_us = 0;  // firmware clock at the time the reading refers to
  double x_rad = 0.0;           // theta~_x
  double y_rad = 0.0;           // theta~_y
  double temp_c = 20.0;
};

// Per-frame conditions decided by the caller (pairing and motion).
struct FrameConditions {
  bool stale = false;   // inclinometer sample farther than the configured gap
  bool moving = false;  // moving or settling
};

struct FixEngineCounters {
  std::uint32_t frames = 0;
  std::uint32_t stars_unidentified = 0;  // ids not in the onboard catalog
  std::uint32_t outliers_rejected = 0;
  std::uint32_t solve_failures = 0;
  std::uint32_t astro_full = 0;          // full reductions of the astronomy
  std::uint32_t astro_fast = 0;          // fast-path advances
  Status last_solve_status = Status::kOk;
};

// Condition number of S_F^T S_F beyond which a fix gets flag bit 3 (still valid when it solved):
// a field under ~0.5 deg. The solve itself fails beyond SolveOptions::max_condition (1e6).
inline constexpr double kIllConditionedWarning = 1e5;
// Epochs within this of the last full reduction use the fast path.
inline constexpr double kFastPathMaxS = 60.0;
// A fix this far (great circle, ~60 km) from the observer the diurnal aberration was computed for
// moves the observer there: the diurnal aberration (at most 0.32") turns with the observer, by
// about 3 mas over 60 km, far below the star noise, so a fix need not re-centre it every time.
inline constexpr double kRecentreRad = 0.01;
// At most this many stars are rejected per fix, and never below this many stars left.
inline constexpr int kMaxRejections = 3;
inline constexpr int kMinStarsAfterRejection = 5;

class FixEngine {
 public:
  // Takes the settings in use (again after every accepted command); clears the pool.
  void configure(const protocol::Settings& s);

  // Adds one frame. Returns true when a FIX is ready in `out` (every frame without pooling; with
  // pooling when the block is full or, sliding, once N frames are in the window). A frame that
  // cannot be used gives an invalid FIX at once (and clears the pool).
  bool add_frame(const st16rt::TrackerResult& tracker, const InclinometerSample& incl,
                 const FrameConditions& cond, protocol::FixMessage& out);

  void reset_pool() { pool_count_ = 0; pool_head_ = 0; }
  const FixEngineCounters& counters() const { return counters_; }
  // The last valid fix (the observer position used for the diurnal aberration).
  bool has_position() const { return has_position_; }

 private:
  struct PooledFrame {
    std::int64_t t_utc_us = 0;
    int n_stars = 0;
    Vec3 g_s = Vec3::Zero();
    bool stale = false;
  };

  bool prepare_astronomy(std::int64_t t_eval_us);
  int fill_frame(const st16rt::TrackerResult& tracker, int slot, const Vec3& g_s);
  bool solve_pool(protocol::FixMessage& out, std::uint16_t flags);
  int build_batch(const std::array<bool, kMaxStars>& use);

  protocol::Settings settings_{};
  InclinometerCalibration incl_cal_{};
  Mat3 c_sa_ = Mat3::Identity();
  NoiseModel noise_{};
  astro::EarthOrientationParams eop_{};
  astro::Atmosphere atmosphere_{};
  astro::ApparentPlace apparent_;
  bool astro_valid_ = false;
  std::int64_t astro_full_t_us_ = 0;   // epoch of the last full reduction
  std::int64_t astro_now_t_us_ = 0;    // epoch the context is at now
  double approx_lat_rad_ = 0.0, approx_lon_rad_ = 0.0;
  bool has_position_ = false;

  int per_frame_ = kMaxStars;   // star rows per pooled frame
  int pool_size_ = 1;           // N
  bool sliding_ = false;
  int pool_count_ = 0, pool_head_ = 0;
  std::array<PooledFrame, kMaxFrames> frames_{};
  std::array<Vec3, kMaxStars> star_f_{};  // rows [slot * per_frame_, ...)
  std::array<Vec3, kMaxStars> star_s_{};
  StarBatch batch_;
  FixEngineCounters counters_;
};

}  // namespace dss::firmware
