#pragma once
// Stationary-fix guard: the sextant is "moving" while the inclinometer's scatter over its last
// samples or the tracker's attitude rate exceeds its threshold, and "settling" for settle_ms after
// that. Either condition flags the fix (FIX bit 5) or holds it, by the configured policy.
#include <array>
#include <cmath>
#include <cstdint>

#include "core/types.hpp"

namespace dss::firmware {

struct MotionLimits {
  double incl_sigma_rad = 30.0 * kRadPerArcsec;
  double rate_rad_per_s = 0.2 * kRadPerDeg;
  std::uint64_t settle_us = 2'000'000;
};

class MotionDetector {
 public:
  static constexpr int kWindow = 8;  // inclinometer samples in the scatter window (1.6 s at 5 Hz)

  void set_limits(const MotionLimits& l) { limits_ = l; }

  void add_inclinometer(std::uint64_t t_mono_us, double x_rad, double y_rad) {
    x_[static_cast<std::size_t>(head_)] = x_rad;
    y_[static_cast<std::size_t>(head_)] = y_rad;
    head_ = (head_ + 1) % kWindow;
    if (count_ < kWindow) ++count_;
    if (count_ >= 3 && std::fmax(std_dev(x_), std_dev(y_)) > limits_.incl_sigma_rad) mark(t_mono_us);
  }

  // Attitude C_SI of consecutive tracker frames (scalar-first quaternions) and their times.
  void add_attitude(std::uint64_t t_mono_us, std::int64_t t_utc_us, const Quat& q_si) {
    if (have_q_) {
      const double dt_s = static_cast<double>(t_utc_us - last_t_utc_us_) * 1e-6;
      if (dt_s > 1e-3 && dt_s < 10.0) {
        const double c = std::fabs(q_si.dot(last_q_));
        const double angle = 2.0 * std::acos(std::fmin(1.0, c));
        last_rate_rad_per_s_ = angle / dt_s;
        if (last_rate_rad_per_s_ > limits_.rate_rad_per_s) mark(t_mono_us);
      }
    }
    have_q_ = true;
    last_q_ = q_si;
    last_t_utc_us_ = t_utc_us;
  }

  // Forget the attitude history (a tracker outage: the next rate would span the gap).
  void reset_attitude() { have_q_ = false; }

  bool moving(std::uint64_t now_us) const {
    return marked_ && now_us - last_motion_us_ < kMovingHoldUs;
  }
  bool settling(std::uint64_t now_us) const {
    return marked_ && !moving(now_us) && now_us - last_motion_us_ < kMovingHoldUs + limits_.settle_us;
  }
  bool moving_or_settling(std::uint64_t now_us) const { return moving(now_us) || settling(now_us); }
  double last_rate_rad_per_s() const { return last_rate_rad_per_s_; }

 private:
  // Motion seen within this long counts as "moving" (one sample period of either sensor).
  static constexpr std::uint64_t kMovingHoldUs = 600'000;

  double std_dev(const std::array<double, kWindow>& v) const {
    double mean = 0.0;
    for (int i = 0; i < count_; ++i) mean += v[static_cast<std::size_t>(i)];
    mean /= count_;
    double ss = 0.0;
    for (int i = 0; i < count_; ++i) {
      const double d = v[static_cast<std::size_t>(i)] - mean;
      ss += d * d;
    }
    return std::sqrt(ss / (count_ - 1));
  }
  void mark(std::uint64_t t) {
    marked_ = true;
    last_motion_us_ = t;
  }

  MotionLimits limits_{};
  std::array<double, kWindow> x_{}, y_{};
  int head_ = 0, count_ = 0;
  bool have_q_ = false;
  Quat last_q_ = Quat::Identity();
  std::int64_t last_t_utc_us_ = 0;
  double last_rate_rad_per_s_ = 0.0;
  bool marked_ = false;
  std::uint64_t last_motion_us_ = 0;
};

}  // namespace dss::firmware
