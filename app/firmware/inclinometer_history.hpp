#pragma once
// The last inclinometer samples, time-tagged on the firmware clock, for pairing each tracker
// frame with the sample nearest in time. Fixed ring, no heap.
#include <array>
#include <cstdint>

#include "core/dss_assert.hpp"
#include "firmware/fix_engine.hpp"

namespace dss::firmware {

class InclinometerHistory {
 public:
  static constexpr int kCapacity = 32;  // 6.4 s at the driver's 5 Hz

  void push(const InclinometerSample& s) {
    DSS_ASSERT(head_ >= 0 && head_ < kCapacity, head_);
    ring_[static_cast<std::size_t>(head_)] = s;
    head_ = (head_ + 1) % kCapacity;
    if (count_ < kCapacity) ++count_;
  }

  // The sample nearest to t_mono_us; false when there is none. `gap_us` = |t - sample time|.
  bool nearest(std::uint64_t t_mono_us, InclinometerSample& out, std::uint64_t& gap_us) const {
    if (count_ == 0) return false;
    std::uint64_t best = UINT64_MAX;
    int best_i = -1;
    for (int k = 0; k < count_; ++k) {
      const InclinometerSample& s = ring_[static_cast<std::size_t>(k)];
      const std::uint64_t gap = s.t_mono_us > t_mono_us ? s.t_mono_us - t_mono_us : t_mono_us - s.t_mono_us;
      if (gap < best) {
        best = gap;
        best_i = k;
      }
    }
    DSS_ASSERT(best_i >= 0 && best_i < count_, best_i);  // every gap is below UINT64_MAX
    out = ring_[static_cast<std::size_t>(best_i)];
    gap_us = best;
    return true;
  }

  int size() const { return count_; }
  void clear() { count_ = head_ = 0; }

 private:
  std::array<InclinometerSample, kCapacity> ring_{};
  int head_ = 0, count_ = 0;
};

}  // namespace dss::firmware
