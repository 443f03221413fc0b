#include "core/dss_assert.hpp"

namespace dss {

namespace {
AssertHandler g_handler = nullptr;
}

AssertHandler set_assert_handler(AssertHandler handler) {
  const AssertHandler previous = g_handler;
  g_handler = handler;
  return previous;
}

void assert_failed(std::uint32_t file_id, std::uint32_t line, std::int32_t value) {
  if (g_handler) g_handler(file_id, line, value);
  __builtin_trap();  // no handler, or one that returned: stop here (on the MCU the watchdog resets)
}

}  // namespace dss
