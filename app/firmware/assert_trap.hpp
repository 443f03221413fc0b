#pragma once
// Where a failed DSS_ASSERT (lib/core/dss_assert.hpp) inside a superloop step lands: run() arms
// the trap around the step's work; the handler counts the failure, latches the first one since
// boot (file id, line, value) and unwinds to run(), which returns false. Nothing on the firmware
// path owns a resource a destructor would have to free (no heap, no locks), so unwinding with
// longjmp loses nothing but the step. An assert outside run() (or a second one while the first
// is being handled) traps, and the watchdog resets the board.
#include <csetjmp>
#include <cstdint>

namespace dss::firmware {

struct AssertRecord {
  std::uint32_t count = 0;  // failed asserts since boot
  std::uint32_t file_id = 0;
  std::uint16_t line = 0;
  std::int32_t value = 0;
};

class AssertTrap {
 public:
  // Installs the handler (once, at start-up).
  static void install();
  template <typename Fn>
  static bool run(Fn&& work) {
    if (setjmp(env_) != 0) return false;
    armed_ = true;
    work();
    armed_ = false;
    return true;
  }
  static const AssertRecord& record() { return record_; }

 private:
  static void on_assert(std::uint32_t file_id, std::uint32_t line, std::int32_t value);
  static std::jmp_buf env_;
  static bool armed_;
  static AssertRecord record_;
};

}  // namespace dss::firmware
