#pragma once
// The firmware's side of the fix pipeline (lib/fix/fix_pipeline.hpp, the same code `dss solve`
// runs): the settings in use become the pipeline's configuration, each tracker result is looked
// up in the on-board catalog and fed to it with the paired inclinometer sample, and the pool
// policy (disjoint blocks of N frames or a sliding window of N; every frame alone while moving)
// decides when a FIX is due. A FIX comes with its INTEGRITY message (docs/integrity.md).
// Allocation-free, bounded work per frame.
#include <cstdint>

#include "fix/fix_pipeline.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::firmware {

// SET_BATCH accepts no pool the pipeline cannot hold.
static_assert(protocol::kMaxFramesPerFix == kMaxFrames);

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
  std::uint32_t outliers_rejected = 0;   // stars excluded by the integrity test
  std::uint32_t solve_failures = 0;
  std::uint32_t integrity_failures = 0;  // FIX sent with flag bit 6
  std::uint32_t astro_full = 0;          // full reductions of the astronomy
  std::uint32_t astro_fast = 0;          // fast-path advances
  Status last_solve_status = Status::kOk;
};

// Condition number of S_F^T S_F beyond which a fix gets flag bit 3 (still valid when it solved):
// a field under ~0.5 deg. The solve itself fails beyond SolveOptions::max_condition (1e6).
inline constexpr double kIllConditionedWarning = 1e5;
// Epochs within this of the last full reduction use the fast path.
inline constexpr double kFastPathMaxS = 60.0;

// The pipeline's configuration from the settings in use (the host builds the same from a
// configuration file: host/solve_pipeline.hpp; both map the integrity settings through
// protocol/integrity_config.hpp).
fix::PipelineConfig pipeline_config(const protocol::Settings& s);

// The FIX and INTEGRITY messages of a pipeline fix (fix_sequence left 0 for the sender).
void fix_messages(const fix::Fix& f, std::uint16_t condition_flags, protocol::FixMessage& fix,
                  protocol::IntegrityMessage& integrity);

class FixEngine {
 public:
  // Takes the settings in use (again after every accepted command); clears the pool.
  void configure(const protocol::Settings& s);

  // Adds one frame. Returns true when a FIX is ready in `out` (every frame without pooling; with
  // pooling when the block is complete or, sliding, once N frames are in the window). A frame
  // refused by its checks stays out of the pool; alone or in a sliding window it gives an
  // invalid FIX at once.
  bool add_frame(const st16rt::TrackerResult& tracker, const InclinometerSample& incl,
                 const FrameConditions& cond, protocol::FixMessage& out);
  // The INTEGRITY message of the FIX add_frame returned last.
  const protocol::IntegrityMessage& last_integrity() const { return integrity_; }

  void reset_pool() { pipeline_.reset_pool(); pool_stale_ = false; }
  const FixEngineCounters& counters() const { return counters_; }
  // The observer position used for the diurnal aberration is known.
  bool has_position() const { return pipeline_.has_observer(); }

 private:
  void feed(const st16rt::TrackerResult& tracker, const InclinometerSample& incl, int pool_frames,
            fix::FrameOutcome& outcome);
  bool emit(const fix::Fix& f, std::uint16_t flags, protocol::FixMessage& out);

  protocol::Settings settings_{};
  fix::FixPipeline pipeline_;
  int pool_size_ = 1;
  bool sliding_ = false;
  bool pool_stale_ = false;
  int frames_since_stale_ = 1 << 20;
  protocol::IntegrityMessage integrity_{};
  FixEngineCounters counters_;
};

}  // namespace dss::firmware
