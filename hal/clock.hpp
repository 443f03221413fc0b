#pragma once
// Monotonic time in microseconds since an arbitrary origin (boot, process start). Never goes
// backwards, unaffected by wall-clock steps; 64 bits so it does not wrap in the life of the
// device. Drivers take `now_us` as an argument to poll() and so never call the clock themselves;
// the superloop / host tool reads it once per iteration.
#include <concepts>
#include <cstdint>

namespace dss::hal {

template <typename T>
concept MonotonicClock = requires(const T& clock) {
  { clock.now_us() } -> std::same_as<std::uint64_t>;
};

// Run-time polymorphic clock for host tools and tests.
class IClock {
 public:
  virtual std::uint64_t now_us() const = 0;

 protected:
  ~IClock() = default;
};
static_assert(MonotonicClock<IClock>);

}  // namespace dss::hal
