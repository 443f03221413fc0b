// dss-replay.elf: the fix engine on one recorded frame, for a deterministic instruction count.
// Run with `qemu-system-arm ... -icount shift=0 -append "frame=PATH"`: one instruction is then
// one nanosecond of virtual time, and TIMER0 (25 MHz) counts 40 instructions per tick. Reports
// the first ("cold": full astronomy reduction + the diurnal-aberration iteration) and the
// following ("warm": Earth-rotation fast path, the steady state at 2 Hz) fixes of the same frame
// stamped 0.5 s apart, again with a calibration covariance configured (its term's cost), then
// the stack high-water mark, on UART0; exits 0 when every fix is valid.
#include <cmath>
#include <cstdint>

#include "firmware/board_options.hpp"
#include "firmware/fix_engine.hpp"
#include "firmware/recorded_frame.hpp"
#include "protocol/nmea.hpp"
#include "mcu/cmsdk_timer_clock.hpp"
#include "mcu/cmsdk_uart.hpp"
#include "mcu/uart_text.hpp"
#include "mcu/semihosting.hpp"

extern "C" std::uint32_t dss_stack_unused_bytes(void);
extern "C" std::uint32_t dss_stack_size_bytes(void);

namespace {

using namespace dss;

mcu::CmsdkUart g_uart0(mcu::kUart0Base);
mcu::CmsdkTimerClock g_clock;
firmware::FixEngine g_engine;
firmware::RecordedFrame g_frame;
std::uint8_t g_file[firmware::kMaxRecordedFrame];
char g_cmdline[256];

void put(const char* s) { mcu::uart_write_text(g_uart0, s); }

void put_int(std::int64_t v) { mcu::uart_write_int(g_uart0, v); }

bool load_frame(const char* path) {
  constexpr std::int32_t kSysOpen = 0x01, kSysRead = 0x06, kSysFlen = 0x0C, kSysClose = 0x02;
  std::uint32_t open_block[3] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(path)), 1u, 0u};
  for (const char* p = path; *p; ++p) ++open_block[2];
  const std::int32_t h = mcu::semihosting_call(kSysOpen, open_block);
  if (h < 0) return false;
  std::uint32_t h_block[1] = {static_cast<std::uint32_t>(h)};
  const std::int32_t len = mcu::semihosting_call(kSysFlen, h_block);
  bool ok = len > 0 && static_cast<std::size_t>(len) <= sizeof g_file;
  if (ok) {
    std::uint32_t rb[3] = {static_cast<std::uint32_t>(h),
                           static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(g_file)),
                           static_cast<std::uint32_t>(len)};
    ok = mcu::semihosting_call(kSysRead, rb) == 0 &&
         firmware::read_recorded_frame(g_file, static_cast<std::size_t>(len), g_frame);
  }
  mcu::semihosting_call(kSysClose, h_block);
  return ok;
}

// The fixes of the recorded frame under `settings`: the first (cold) and kWarmRuns more of the
// same stars re-stamped 0.5 s apart (warm), timed in TIMER0 ticks.
struct FixTimes {
  std::uint64_t cold_ticks = 0, warm_min = UINT64_MAX, warm_max = 0;
  protocol::FixMessage first;  // the frame at its own time
  bool all_valid = true;
};

FixTimes time_fixes(const protocol::Settings& settings) {
  constexpr int kWarmRuns = 8;
  g_engine.configure(settings);
  firmware::InclinometerSample incl;
  incl.x_rad = g_frame.x_deg * kRadPerDeg;
  incl.y_rad = g_frame.y_deg * kRadPerDeg;
  incl.temp_c = g_frame.temp_c;
  FixTimes t;
  for (int run = 0; run <= kWarmRuns; ++run) {
    st16rt::TrackerResult r = g_frame.tracker;
    r.t_exposure_us += 500000LL * run;
    protocol::FixMessage fix;
    const std::uint64_t t0 = g_clock.now_ticks();
    const bool got = g_engine.add_frame(r, incl, firmware::FrameConditions{}, fix);
    const std::uint64_t dt = g_clock.now_ticks() - t0;
    t.all_valid = t.all_valid && got && (fix.flags & protocol::kFixValid);
    if (run == 0) {
      t.cold_ticks = dt;
      t.first = fix;
      continue;
    }
    if (dt < t.warm_min) t.warm_min = dt;
    if (dt > t.warm_max) t.warm_max = dt;
  }
  return t;
}

// A calibration covariance of a short campaign's size (diagonal factor: the term's cost does not
// depend on the values).
protocol::Settings with_calibration_cov() {
  constexpr double kSigma[protocol::kCovParams] = {5e-6, 5e-6, 8e-6, 5e-6, 5e-6, 8e-6, 0.05,
                                                   2e-6, 1e-4, 1e-4, 2e-5, 2e-5, 2e-7, 2e-7};
  protocol::Settings s;
  s.calibration_cov.present = 1;
  for (int i = 0; i < protocol::kCovParams; ++i)
    s.calibration_cov.factor[protocol::cov_factor_index(i, i)] = static_cast<float>(kSigma[i]);
  return s;
}

}  // namespace

int main() {
  g_clock.start();
  g_uart0.enable();
  std::uint32_t block[2] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(g_cmdline)),
                            sizeof g_cmdline - 1};
  firmware::BoardOptions options;
  if (mcu::semihosting_call(0x15, block) == 0) {
    g_cmdline[block[1] < sizeof g_cmdline ? block[1] : sizeof g_cmdline - 1] = '\0';
    firmware::parse_board_options(g_cmdline, options);
  }
  if (!load_frame(options.frame)) {
    put("replay: cannot read the recorded frame (frame=PATH)\n");
    return 2;
  }
  const FixTimes plain = time_fixes(protocol::Settings{});
  const firmware::FixEngineCounters plain_counters = g_engine.counters();
  const FixTimes cov = time_fixes(with_calibration_cov());
  const protocol::FixMessage& first = plain.first;
  const bool all_valid = plain.all_valid && cov.all_valid;
  // The NMEA sentences of that fix (all four), timed like the solve.
  protocol::NmeaSettings nmea;
  nmea.enabled = 1;
  std::uint32_t nmea_chars = 0;
  const std::uint64_t n0 = g_clock.now_ticks();
  protocol::nmea::for_each_sentence(first, nmea, [&](const char*, std::size_t n) { nmea_chars += static_cast<std::uint32_t>(n); });
  const std::uint64_t nmea_ticks = g_clock.now_ticks() - n0;
  put("replay: n_stars=");
  put_int(first.n_stars);
  put(" valid=");
  put_int(all_valid ? 1 : 0);
  put(" lat_udeg=");
  put_int(std::llround(first.lat_rad * kDegPerRad * 1e6));
  put(" lon_udeg=");
  put_int(std::llround(first.lon_rad * kDegPerRad * 1e6));
  put(" sigma_geo_m=");
  put_int(std::llround(first.sigma_geo_m));
  put(" cold_instructions=");
  put_int(static_cast<std::int64_t>(plain.cold_ticks * 40u));
  put(" warm_instructions=");
  put_int(static_cast<std::int64_t>(plain.warm_min * 40u));
  put("-");
  put_int(static_cast<std::int64_t>(plain.warm_max * 40u));
  put(" warm_cov_instructions=");
  put_int(static_cast<std::int64_t>(cov.warm_min * 40u));
  put("-");
  put_int(static_cast<std::int64_t>(cov.warm_max * 40u));
  put(" sigma_geo_cov_m=");
  put_int(std::llround(cov.first.sigma_geo_m));
  put(" nmea_instructions=");
  put_int(static_cast<std::int64_t>(nmea_ticks * 40u));
  put(" nmea_chars=");
  put_int(nmea_chars);
  put(" stack_used_bytes=");
  put_int(dss_stack_size_bytes() - dss_stack_unused_bytes());
  put(" astro_full=");
  put_int(plain_counters.astro_full);
  put(" astro_fast=");
  put_int(plain_counters.astro_fast);
  put("\n");
  return all_valid ? 0 : 1;
}
