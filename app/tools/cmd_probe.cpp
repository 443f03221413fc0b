// `dss probe`: talks to one sensor (real or emulated) through its driver and prints each reading
// as one JSON line on stdout; the driver's error counters as one JSON line on stderr at exit.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <thread>

#include "hal/posix/fd_port.hpp"
#include "st16rt/st16rt_driver.hpp"
#include "tools/port_spec.hpp"
#include "tools/subcommands.hpp"
#include "tufftilt/d801_driver.hpp"

namespace dss::tools {

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::string iso_utc_ms(std::int64_t t_us) {
  const std::int64_t ms = (t_us >= 0 ? t_us : t_us - 999) / 1000;
  std::time_t s = static_cast<std::time_t>(ms >= 0 ? ms / 1000 : (ms - 999) / 1000);
  const int frac = static_cast<int>(ms - static_cast<std::int64_t>(s) * 1000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, frac);
  return buf;
}

nlohmann::json tilt_counters(const tufftilt::D801DriverCounters& c) {
  return {{"requests", c.requests}, {"readings", c.readings}, {"lost", c.lost}, {"retries", c.retries},
          {"timeouts", c.timeouts}, {"rejected_replies", c.rejected_replies},
          {"unsolicited", c.unsolicited}, {"startups", c.startups}, {"write_errors", c.write_errors},
          {"read_errors", c.read_errors}, {"disconnects", c.disconnects},
          {"line", {{"bytes", c.line.bytes}, {"lines", c.line.lines}, {"error_replies", c.line.error_replies},
                    {"echoes", c.line.echoes}, {"checksum_errors", c.line.checksum_errors},
                    {"format_errors", c.line.format_errors}, {"out_of_range", c.line.out_of_range},
                    {"overlong", c.line.overlong}, {"garbage_lines", c.line.garbage_lines}}}};
}

nlohmann::json st16_counters(const st16rt::St16Counters& c) {
  return {{"requests", c.requests}, {"results", c.results}, {"lost", c.lost}, {"retries", c.retries},
          {"timeouts", c.timeouts}, {"naks", c.naks}, {"stale_replies", c.stale_replies},
          {"misaddressed", c.misaddressed}, {"fragment_errors", c.fragment_errors},
          {"bad_results", c.bad_results}, {"last_result_error", st16rt::to_string(c.last_result_error)},
          {"write_errors", c.write_errors}, {"read_errors", c.read_errors}, {"disconnects", c.disconnects},
          {"link", {{"bytes", c.link.bytes}, {"frames", c.link.frames}, {"crc_errors", c.link.crc_errors},
                    {"runts", c.link.runts}, {"overlong", c.link.overlong},
                    {"framing_errors", c.link.framing_errors}, {"garbage_bytes", c.link.garbage_bytes}}}};
}

nlohmann::ordered_json st16_json(const st16rt::TrackerResult& r) {
  nlohmann::ordered_json stars = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.n_stars; ++i) {
    const auto& s = r.stars[i];
    stars.push_back({{"id", s.id}, {"v", {s.v_s[0], s.v_s[1], s.v_s[2]}}, {"mag", s.mag}});
  }
  nlohmann::ordered_json j = {{"t", iso_utc_ms(r.t_exposure_us)}, {"t_exposure_us", r.t_exposure_us},
                      {"frame_counter", r.frame_counter}, {"exposure_us", r.exposure_us},
                      {"attitude_valid", r.attitude_valid}, {"stars", stars}};
  if (r.attitude_valid) j["q_si"] = {r.q_si[0], r.q_si[1], r.q_si[2], r.q_si[3]};
  return j;
}

// Polls `drv` until `count` readings (0: until a signal), or `idle_s` without one.
template <typename Driver, typename OnEvent>
int loop(Driver& drv, int count, double idle_s, const std::string& port, std::uint32_t baud,
         OnEvent&& on_event) {
  const hal::posix::PosixClock clock;
  std::uint64_t last_us = clock.now_us();
  int got = 0;
  while (!g_stop.load() && (count == 0 || got < count)) {
    const std::uint64_t now = clock.now_us();
    if (on_event(drv.poll(now))) {
      ++got;
      last_us = now;
    }
    if (static_cast<double>(now - last_us) * 1e-6 > idle_s) {
      std::fprintf(stderr,
                   "dss probe: no reading from %s in %.1f s%s (is the sensor connected, powered and at %u baud?)\n",
                   port.c_str(), idle_s, drv.disconnected() ? "; the port is disconnected" : "", baud);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return got > 0 || count == 0 ? 0 : 1;
}

}  // namespace

int run_probe(int argc, char** argv) {
  CLI::App app{"Read a sensor through its driver: one JSON line per reading on stdout, the driver's\n"
               "error counters as one JSON line on stderr at exit. PORT: a tty path (/dev/ttyUSB0),\n"
               "tcp:HOST:PORT (an emulator started with --tcp), or usb:VID:PID[:SERIAL] (hex)."};
  app.name("dss probe");
  std::string tilt_port, st16_port;
  int count = 0;
  std::uint32_t baud = 0;
  double idle_s = 10.0;
  double period_s = 0.0;
  std::string format = "xdr";
  auto* t = app.add_option("--tilt", tilt_port, "Tuff Tilt Digital (D801) inclinometer on PORT");
  auto* s = app.add_option("--st16", st16_port, "ST-16RT star tracker on PORT");
  t->excludes(s);
  app.add_option("--count", count, "stop after N readings (0: until Ctrl-C)")->check(CLI::Range(0, 100000000));
  app.add_option("--baud", baud, "line rate (default: the sensor's, 9600 tilt / 115200 tracker)")
      ->check(CLI::Range(50u, 20000000u));
  app.add_option("--idle-timeout-s", idle_s, "give up after this long without a reading")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--period-s", period_s, "request period (default: the driver's)")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--tilt-format", format, "output format the inclinometer is set to")
      ->check(CLI::IsMember({"xdr", "sim"}));
  CLI11_PARSE(app, argc, argv);
  if (tilt_port.empty() == st16_port.empty()) {
    std::fprintf(stderr, "dss probe: give exactly one of --tilt PORT or --st16 PORT (see --help)\n");
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  const bool tilt = !tilt_port.empty();
  const std::string& spec = tilt ? tilt_port : st16_port;
  if (baud == 0) baud = tilt ? tufftilt::wire::kBaud : st16rt::wire::kBaud;
  std::string error;
  auto opened = open_port(spec, hal::line_8n1(baud), error);
  if (!opened) {
    std::fprintf(stderr, "dss probe: %s\n", error.c_str());
    return 1;
  }
  hal::ISerialPort& port = opened->port();
  int rc = 0;
  if (tilt) {
    tufftilt::D801Config cfg;
    cfg.format = format == "sim" ? tufftilt::D801Format::kSim : tufftilt::D801Format::kXdr;
    if (period_s > 0) cfg.period_us = static_cast<std::uint64_t>(period_s * 1e6);
    tufftilt::D801Driver<hal::ISerialPort> drv(port, cfg);
    rc = loop(drv, count, idle_s, spec, baud, [&](tufftilt::D801DriverEvent e) {
      if (e != tufftilt::D801DriverEvent::kReading) return false;
      const auto& r = drv.reading();
      std::printf("%s\n", nlohmann::ordered_json{{"x_deg", r.x_deg}, {"y_deg", r.y_deg}, {"temp_c", r.temp_c}}.dump().c_str());
      std::fflush(stdout);
      return true;
    });
    std::fprintf(stderr, "%s\n", nlohmann::json{{"counters", tilt_counters(drv.counters())}}.dump().c_str());
  } else {
    st16rt::St16Config cfg;
    if (period_s > 0) cfg.period_us = static_cast<std::uint64_t>(period_s * 1e6);
    st16rt::St16Driver<hal::ISerialPort> drv(port, cfg);
    rc = loop(drv, count, idle_s, spec, baud, [&](st16rt::St16Event e) {
      if (e != st16rt::St16Event::kResult) return false;
      std::printf("%s\n", st16_json(drv.result()).dump().c_str());
      std::fflush(stdout);
      return true;
    });
    std::fprintf(stderr, "%s\n", nlohmann::json{{"counters", st16_counters(drv.counters())}}.dump().c_str());
  }
  return rc;
}

}  // namespace dss::tools
