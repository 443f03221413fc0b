#include "firmware/assert_trap.hpp"

#include "core/dss_assert.hpp"

namespace dss::firmware {

std::jmp_buf AssertTrap::env_;
bool AssertTrap::armed_ = false;
AssertRecord AssertTrap::record_{};

void AssertTrap::install() { set_assert_handler(&AssertTrap::on_assert); }

void AssertTrap::on_assert(std::uint32_t file_id, std::uint32_t line, std::int32_t value) {
  if (record_.count++ == 0) {
    record_.file_id = file_id;
    record_.line = static_cast<std::uint16_t>(line > 0xFFFFu ? 0xFFFFu : line);
    record_.value = value;
  }
  if (!armed_) return;  // assert_failed traps
  armed_ = false;
  std::longjmp(env_, 1);
}

}  // namespace dss::firmware
