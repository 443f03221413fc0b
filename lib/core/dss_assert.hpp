#pragma once
// DSS_ASSERT(cond) / DSS_ASSERT(cond, value): an invariant of the firmware path, checked in every
// build (in the style of F Prime's FW_ASSERT). A failure calls the installed handler with the
// source file's id, the line and the value (an index, a size; 0 when none is given), and never
// continues past the violated invariant: the superloop's handler unwinds to the end of its step
// and enters the safe state (app/firmware/assert_trap.hpp, docs/faults.md); without a handler
// the program traps. The file id is the FNV-1a hash of the file's name without its directory,
// computed at compile time, so no path string is kept in flash (`dss decode` names the file).
#include <cstdint>
#include <type_traits>

namespace dss {

// FNV-1a (32 bit) of the part of `path` after its last '/'.
constexpr std::uint32_t source_file_id(const char* path) {
  const char* name = path;
  for (const char* p = path; *p; ++p)
    if (*p == '/') name = p + 1;
  std::uint32_t h = 2166136261u;
  for (const char* p = name; *p; ++p) h = (h ^ static_cast<std::uint8_t>(*p)) * 16777619u;
  return h;
}

// A handler must not return; the default one traps.
using AssertHandler = void (*)(std::uint32_t file_id, std::uint32_t line, std::int32_t value);
// Installs `handler` (nullptr: the default) and returns the previous one.
AssertHandler set_assert_handler(AssertHandler handler);
[[noreturn]] void assert_failed(std::uint32_t file_id, std::uint32_t line, std::int32_t value);

constexpr std::int32_t assert_value() { return 0; }
// The value latched with the failure: an integer (clamped to 32 bits) or an enumerator.
template <typename T>
constexpr std::int32_t assert_value(T v) {
  if constexpr (std::is_enum_v<T>) {
    return assert_value(static_cast<std::underlying_type_t<T>>(v));
  } else {
    static_assert(std::is_integral_v<T>, "DSS_ASSERT latches an integer value");
    if constexpr (std::is_signed_v<T>) {
      const auto w = static_cast<std::int64_t>(v);  // widened: no comparison is always true
      return w < INT32_MIN ? INT32_MIN : w > INT32_MAX ? INT32_MAX : static_cast<std::int32_t>(w);
    } else {
      const auto w = static_cast<std::uint64_t>(v);
      return w > static_cast<std::uint64_t>(INT32_MAX) ? INT32_MAX : static_cast<std::int32_t>(w);
    }
  }
}

}  // namespace dss

#define DSS_ASSERT(cond, ...)                                                                          \
  do {                                                                                                 \
    if (!(cond)) [[unlikely]]                                                                          \
      ::dss::assert_failed(std::integral_constant<std::uint32_t, ::dss::source_file_id(__FILE__)>::value, \
                           __LINE__, ::dss::assert_value(__VA_ARGS__));                                \
  } while (false)
