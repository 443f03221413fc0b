#pragma once
// The fix pipeline, once for the firmware and the host (docs/integrity.md):
//   inclinometer reading -> checks (stops, temperature, frozen) -> calibration (eq. 56, 7, 53, 6)
//   -> C_SA -> g~_S; the astronomy at the stamped time + dt (full reduction, or the Earth-rotation
//   fast path within fast_path_max_s of the last full one; UT1 continuous across leap seconds from
//   the first frame's dut1); per star: catalog place -> apparent place s_F, measured apparent
//   vector -> refraction removed about the measured vertical -> s~_S;
//   per frame: stuck/duplicate refusal, the chi-square test and exclusion, then the frame's sums
//   (normal equations, covariance terms, test terms: all 3 x 3) added to the pool;
//   per pool: the test across frames (inclinometer blocks), the solve (eq. 25 or 17-22), the
//   covariance (eq. 46-52 plus the floor and the calibration's own, calibration_covariance.hpp), the protection level, astronomic -> geodetic
//   (phi = Phi - xi, lambda = Lambda - eta / cos phi), the latitude bias dphi, the pole fold,
//   and on a body that reports planetocentric latitudes (Mars, the Moon: docs/bodies.md) the
//   planetocentric latitude of the observer at h_m.
// Catalog lookup and identification stay with the caller (on-board table or host catalog): it
// hands each star's place to add_star. Allocation-free; O(1) memory in the number of frames.
#include <array>
#include <cstdint>

#include "astro/apparent_place.hpp"
#include "astro/refraction.hpp"
#include "core/calibration_covariance.hpp"
#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/inclinometer_model.hpp"
#include "fix/centered_sums.hpp"
#include "fix/integrity.hpp"

namespace dss::fix {

struct InclinometerChecks {
  double stop_rad = 50.0 * kRadPerDeg;  // the sensor's range: readings within 0.01 deg refused
  double temp_min_c = -40.0;            // the calibrated temperature range
  double temp_max_c = 85.0;
  int frozen_frames = 0;                // identical readings in a row that mean frozen (0: off)
};

struct PipelineConfig {
  InclinometerCalibration incl;
  // Covariance of the calibration in use (incl, dt_s, dphi_rad): J_c P_c J_c^T joins every
  // fix's covariance, once per pool (docs/calibration.md, "Calibration uncertainty in fixes").
  CalibrationCovariance calibration_cov;
  Mat3 c_sa = Mat3::Identity();
  NoiseModel noise;
  astro::EarthOrientationParams eop;
  astro::Atmosphere atmosphere;
  double dt_s = 0.0;          // timing offset (eq. 54)
  double dphi_rad = 0.0;      // latitude bias (eq. 55)
  double xi_rad = 0.0, eta_rad = 0.0;  // deflection of the vertical
  bool unit_norm = false;
  IntegrityConfig integrity;
  InclinometerChecks incl_checks;
  double fast_path_max_s = 60.0;
  double max_condition = SolveOptions{}.max_condition;
  double h_m = 0.0;
  bool diurnal_aberration = true;
  astro::NutationFn nutation = &astro::nutation_iau2000b;
  const astro::LeapSecondTable* leap_seconds = nullptr;  // nullptr: the built-in table
  // The body (docs/bodies.md): its orientation, ephemeris, surface and air. Off the Earth the
  // EOP are ignored; on Mars the refraction model is the CO2 one; an airless body refuses a
  // nonzero pressure (configure: kInvalidInput).
  astro::BodyId body = astro::BodyId::kEarth;
};

// A fix as the pipeline gives it (the firmware and the host format it their own way).
struct Fix {
  astro::UtcTime t;            // mean time of the pooled frames (stamped)
  bool valid = false;
  Status solve_status = Status::kNoData;
  Integrity integrity = Integrity::kNotSolved;
  Vec3 g_f = Vec3::Zero();
  // Geodetic on the Earth; planetocentric (of the observer at h_m) on Mars and the Moon.
  double lat_rad = 0.0, lon_rad = 0.0;
  double lat_planetographic_rad = 0.0;  // of the ellipsoid normal (the geodetic latitude)
  FixCovariance cov;
  double condition = 0.0;
  double rms_residual_rad = 0.0;
  int n_stars = 0, n_frames = 0, n_excluded = 0;
  bool pl_available = false;
  double protection_level_m = 0.0;
};

struct FrameOutcome {
  Integrity integrity = Integrity::kOk;
  Status status = Status::kOk;  // kTooFewStars, astronomy failures, ...
  bool accepted = false;        // the frame's sums went into the pool
  int n_used = 0, n_excluded = 0;
  RowMask used = 0;             // the rows (in add_star order) the frame's sums hold
};

struct PipelineCounters {
  std::uint32_t astro_full = 0, astro_fast = 0;
  std::uint32_t stars_dropped = 0;    // beyond kMaxRowsPerFrame in one frame
  std::uint32_t stars_excluded = 0;   // by the integrity test
  std::uint32_t frames_refused = 0;   // by any check
  std::uint32_t leap_crossings = 0;   // frames whose TAI - UTC differs from the first frame's
  std::array<std::uint32_t, kIntegrityCount> by_integrity{};  // frame outcomes
};

class FixPipeline {
 public:
  // Takes the configuration; clears the pool and the astronomy (EOP may have changed).
  Status configure(const PipelineConfig& config);
  const PipelineConfig& config() const { return config_; }

  // Starts a frame: inclinometer checks and calibration, the astronomy at stamped + dt.
  // kOk, or the reason the frame cannot be used (add_star then refuses; end_frame, always
  // called, records the refusal in the pool).
  FrameOutcome begin_frame(const astro::UtcTime& stamped, const InclinometerReading& reading);
  // The context of the started frame (for identification and heading).
  const astro::ApparentPlace& apparent() const { return apparent_; }
  const Vec3& gravity_s() const { return rows_.g_s; }
  const Vec3& gravity_a() const { return g_a_; }
  Vec3 airless_s(const Vec3& v_s) const;
  // One measured star with its catalog place. False when the frame holds no more rows.
  bool add_star(const Vec3& v_s, const astro::StarPlace& place, std::uint32_t id);
  int frame_stars() const { return rows_.n; }
  // Checks, tests and (if it passes or is repaired by exclusion) adds the frame to the pool.
  // pool_frames: how many frames the fix will pool (shares the fault hypotheses out).
  FrameOutcome end_frame(int pool_frames);

  int pool_frames_attempted() const { return attempted_; }
  int pool_frames_accumulated() const { return accumulated_; }
  void reset_pool();
  void drop_oldest();  // sliding window (pools of at most kMaxFrames frames)

  // The fix of the frames in the pool (the pool is kept: call reset_pool or drop_oldest).
  Fix solve_pool();

  // A deflection of the vertical evaluated at the fix by the host (docs/gravity.md): the next
  // fixes, and to_geodetic, use it.
  void set_deflection(double xi_rad, double eta_rad) {
    config_.xi_rad = xi_rad;
    config_.eta_rad = eta_rad;
  }
  // A solved fix's latitude and longitude from its g_f under the configured deflection and dphi.
  void to_geodetic(Fix& fix) const;

  bool has_observer() const { return has_observer_; }
  const PipelineCounters& counters() const { return counters_; }

 private:
  struct Slot {
    astro::UtcTime t;           // stamped time of the slot's first frame
    double t_offset_sum_s = 0;  // sum of its frames' offsets from the pool's first frame
    int n_frames = 0;
    NormalEquations ne;         // unweighted: the solve
    Mat3 cov_middle = Mat3::Zero();  // eq. 46's middle term (FrameCovarianceSums::middle)
    Mat3 g_sum = Mat3::Zero();       // sum of the frames' G_k: the calibration term
    Vec3 reading_sum = Vec3::Zero(); // sum of the frames' raw theta_x, theta_y, temperature
    CenteredSums weighted;      // sum w s s^T etc.: the RMS residual
    CenteredSums reduced;       // the same less the inclinometer block: the pool test
    Mat3 q_scaled = Mat3::Zero();  // the fault bound (integrity.hpp)
    double pl_fault_m = 0.0;    // the frame's own fault bound (pools of one frame)
    bool pl_available = true;
    int n_excluded = 0;
    void merge(const Slot& o);
  };

  FrameOutcome start_frame(const astro::UtcTime& stamped, const InclinometerReading& reading);
  bool prepare_astronomy(const astro::UtcTime& t_eval);
  bool refuse_duplicates(FrameOutcome& out) const;
  void recentre_observer();
  void fill_slot(Slot& slot, RowMask use, const FrameOutcome& outcome, int pool_frames);
  Slot pool_total(int skip) const;
  Mat3 calibration_term(const Slot& total, const GravitySolution& solution) const;
  bool test_pool(Fix& fix, int& skip);
  const Ellipsoid& surface() const { return astro::body(config_.body).surface; }

  PipelineConfig config_{};
  double var_star_ = 0.0, var_weight_ = 1.0;
  astro::ApparentPlace apparent_;
  astro::Refraction refraction_{astro::Atmosphere{}};
  ThresholdTable thresholds_;
  MissedDetection missed_;
  bool astro_valid_ = false;
  astro::UtcTime astro_full_t_{}, astro_now_t_{};
  bool have_first_ = false;
  std::int32_t first_tai_minus_utc_s_ = 0;
  bool has_observer_ = false;
  double observer_lat_rad_ = 0.0, observer_lon_rad_ = 0.0;
  Vec3 observer_g_f_ = Vec3::Zero();

  // Inclinometer frozen check.
  InclinometerReading last_reading_{};
  int same_readings_ = 0;

  // The frame being built.
  astro::UtcTime frame_t_{};
  Vec3 g_a_ = Vec3::Zero();
  InclinometerReading reading_{};
  FrameRows rows_;
  std::array<astro::StarPlace, kMaxRowsPerFrame> places_{};
  std::array<std::uint32_t, kMaxRowsPerFrame> ids_{};
  std::array<Vec3, kMaxRowsPerFrame> v_s_{};

  // The pool: a ring of per-frame slots (beyond kMaxFrames frames, frames merge into slots).
  std::array<Slot, kMaxFrames> slots_{};
  int head_ = 0, n_slots_ = 0, attempted_ = 0, accumulated_ = 0, pool_excluded_ = 0;
  int refused_stars_ = 0;     // stars of refused frames (block pools)
  FrameOutcome pending_;      // begin_frame's verdict on the frame being built
  astro::UtcTime pool_t0_{};
  Integrity worst_refusal_ = Integrity::kOk;
  PipelineCounters counters_;
};

}  // namespace dss::fix
