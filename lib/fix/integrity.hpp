#pragma once
// Integrity of one frame's solve (docs/integrity.md), allocation-free:
//   test: the weighted residual sum of squares T = min_g sum e_i^2 / p_i, p_i = sigma_s^2
//   (1 - gamma_i^2) (eq. 39, 48), from the raw (unnormalised) solve: a chi-square with N - 3
//   degrees of freedom (N - 2 for the unit-norm solve). The inclinometer error and every error
//   common to the frame's stars lie in the span of S_F and are absorbed, so one frame's
//   residuals carry star noise only.
//   detection and exclusion: when T exceeds the threshold for p_false_alarm, the subset of up to
//   max_excluded stars whose removal passes the test with the smallest statistic (exhaustive for
//   one and two stars, greedy beyond) and leaves a well-conditioned geometry is removed.
//   protection level: the GNSS slope construction: for each single (and, with max_excluded >= 2,
//   pair) fault hypothesis the largest horizontal error per unit of test non-centrality, times
//   the non-centrality the test misses with the hypothesis' allotted probability, and the
//   fault-free bound from the covariance.
#include <cstdint>

#include "core/types.hpp"

namespace dss::fix {

inline constexpr int kMaxRowsPerFrame = kMaxStars;  // star rows one frame holds (FDE masks: 64 bits)
using RowMask = std::uint64_t;

struct IntegrityConfig {
  double p_false_alarm = 1e-3;
  double integrity_risk = 1e-7;
  double p_fault_per_star = 1e-3;
  int max_excluded = 2;
};

// What the test and exclusion concluded about a frame or a pool.
enum class Integrity : std::uint8_t {
  kOk = 0,             // test passed
  kExcluded,           // test failed, passed again after excluding stars (or a frame)
  kUnavailable,        // too few stars to test (N = 3) or to exclude (N = 4): no protection level
  kTestFailed,         // failed and no permitted exclusion restores consistency
  kStuckVectors,       // two or more measured vectors identical (stuck or duplicated list)
  kDuplicateStar,      // two measured stars given the same catalog star
  kInclinometerStop,   // a reading at the +-50 deg stops
  kInclinometerFrozen, // the same reading, bit for bit, for too many frames
  kInclinometerTemperature,  // outside the calibrated temperature range
  kNotSolved,          // the solve itself failed (too few stars, geometry): nothing to test
};
inline constexpr int kIntegrityCount = 10;
const char* to_string(Integrity s);  // the fix line's "integrity" value

// The fix is valid only in these states.
constexpr bool integrity_allows_fix(Integrity s) {
  return s == Integrity::kOk || s == Integrity::kExcluded || s == Integrity::kUnavailable;
}

// The rows of one frame after lookup and refraction removal: s_F, s~_S and the frame's g~_S.
struct FrameRows {
  int n = 0;
  std::array<Vec3, kMaxRowsPerFrame> s_f{};
  std::array<Vec3, kMaxRowsPerFrame> s_s{};
  Vec3 g_s = Vec3::Zero();
  double gamma(int i) const { return s_s[static_cast<std::size_t>(i)].dot(g_s); }
};

inline RowMask all_rows(int n) { return n >= 64 ? ~RowMask{0} : ((RowMask{1} << n) - 1); }
inline int popcount(RowMask m) { return __builtin_popcountll(m); }

// Star weight 1 / p_i with p_i = sigma_s^2 (1 - gamma_i^2), 1 - gamma^2 floored at 1e-6.
double star_weight(double gamma, double var_star);

// Thresholds: chi-square quantiles for a false-alarm probability, cached per degree of freedom
// (computed once each on first use; beyond the cache the Wilson-Hilferty approximation).
class ThresholdTable {
 public:
  void configure(double p_false_alarm);
  double threshold(int dof);
 private:
  double p_false_alarm_ = 1e-3;
  double z_ = 3.09;
  std::array<double, kMaxStars + 1> cache_{};
};

// The statistic of a star subset and its degrees of freedom (dof <= 0: no test possible).
struct TestResult {
  double statistic = 0.0;
  int dof = 0;
  bool computed = false;  // the weighted normal matrix was invertible
};
TestResult frame_statistic(const FrameRows& rows, RowMask use, double var_star, bool unit_norm);

// Degrees of freedom lost to the solve.
constexpr int solve_parameters(bool unit_norm) { return unit_norm ? 2 : 3; }

struct ExclusionResult {
  Integrity state = Integrity::kOk;
  RowMask use = 0;
  int n_excluded = 0;
  TestResult test;
};
// The test and, on failure, the exclusion search. max_condition: the solve's condition limit
// (an exclusion that leaves a worse geometry is no fix).
ExclusionResult test_and_exclude(const FrameRows& rows, double var_star, bool unit_norm,
                                 const IntegrityConfig& config, double max_condition,
                                 ThresholdTable& thresholds);

// The fault part of a frame's protection level in the tangent plane: per unit of the test's
// non-centrality sqrt(lambda), the largest horizontal error of each hypothesis (metres, with the
// local radii), and each hypothesis' non-centrality for its missed-detection allocation.
struct FaultBound {
  double pl_fault_m = 0.0;  // max over hypotheses of slope * sqrt(lambda)
  Mat3 q_scaled = Mat3::Zero();  // sum_i lambda s_i s_i^T / q_i: the pool's bound (see pool)
};
// The non-centralities of the hypotheses for a frame of n stars (remembered: warm fixes of the
// same star count do not recompute the quantiles).
struct MissedDetection {
  double mu_single = 0.0, mu_pair = 0.0;
  bool pairs = false;
  void update(double threshold, int n, int pool_frames, const IntegrityConfig& config);
 private:
  int n_ = -1, frames_ = -1;
  double threshold_ = -1.0;
};
// g_f: the solution; north_m/east_m: the local north and east unit vectors scaled by the
// radii of curvature (metres per radian); h_inv: (S_F^T S_F)^-1 of the used rows; pool_frames:
// frames the fix will pool (the hypotheses are shared out over all their stars).
FaultBound fault_bound(const FrameRows& rows, RowMask use, double var_star, const Mat3& h_inv,
                       const Vec3& north_m, const Vec3& east_m, const IntegrityConfig& config,
                       int pool_frames, double threshold, MissedDetection& md);

// Fault-free horizontal bound: k(risk) times the major-axis sigma of the north/east covariance.
double fault_free_bound_m(const Mat2& cov_north_east_m2, double integrity_risk);

// sqrt(lambda) that a chi-square test at `threshold` misses with probability p_missed
// (conservative: sqrt(threshold) + z(1 - p_missed)); 0 when p_missed >= 1/2.
double missed_noncentrality_root(double threshold, double p_missed);

}  // namespace dss::fix
