// `dss hil`: the firmware in the loop. Starts the firmware (dss-firmware.elf in QEMU's
// mps2-an500 by default, `--host` for dss-firmware-host), the ST-16RT and Tuff Tilt emulators on
// its sensor UARTs (UART1, UART2) looking at a simulated site through the real sky, and the frame
// decoder on its fix link (UART0); sets its time, noise and calibration over the command channel
// and prints every line it sends (fix lines with their error against the truth) as they come:
// JSON lines, or the live table on a terminal (live_output.hpp); --plot draws the run at the end.
// Faults on every link on request: bytes dropped/flipped by the emulators, an inclinometer
// unplugged and a stalled tracker for a while, bits flipped on the fix link, a corrupted command.
// `--nmea FILE` enables the firmware's NMEA output (UART3 in QEMU, --nmea on the host build) and
// saves its bytes (docs/nmea.md).
// `--host` runs in lockstep (hil_lockstep.hpp): one simulated clock for the firmware and the
// emulators, so the run is a pure function of its seed and options. QEMU runs with -icount and
// the emulators on its virtual clock (qemu_clock.hpp); --qemu-record/--qemu-replay add QEMU's
// record/replay. `--real-time` keeps the wall clock (QEMU without -icount, or the host build over
// TCP links).
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "astro/body.hpp"
#include "core/geodesy.hpp"
#include "emulators/runner.hpp"
#include "emulators/st16_device.hpp"
#include "emulators/tilt_device.hpp"
#include "hal/posix/fd_port.hpp"
#include "hal/posix/tcp_port.hpp"
#include "hil/real_sky_source.hpp"
#include "host/frame_json.hpp"
#include "protocol/commands.hpp"
#include "protocol/frame.hpp"
#include "protocol/nmea.hpp"
#include "tools/fix_plot.hpp"
#include "tools/fix_truth.hpp"
#include "tools/hil_lockstep.hpp"
#include "tools/interrupt.hpp"
#include "tools/live_output.hpp"
#include "tools/paced_port.hpp"
#include "tools/qemu_clock.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"

extern char** environ;

namespace dss::tools {

namespace {

// QEMU creates its QMP socket before it runs the guest; a loaded host may take a while.
constexpr int kQmpConnectTimeoutMs = 10'000;
// -icount shift of --qemu-record/--qemu-replay: 2 ns per instruction.
constexpr int kRecordIcountShift = 1;

struct HilOptions {
  bool host = false, real_time = false;
  std::uint64_t step_us = 1000;
  int icount_shift = 3;
  std::string qemu_record, qemu_replay;
  std::string elf, firmware_host, raw_path, truth_path, storage, nmea_path, board;
  int frames = 60;
  double timeout_s = 0.0;
  std::uint32_t chunk_delay_us = 0;
  int pool = 1;
  bool quiet_status = false, json = false;
  std::string plot_path;
  // Scene.
  double lat_deg = 0, lon_deg = 0, h_m = 0, beta_deg = 1.5, gamma_deg = -0.8;
  double heading_deg = std::numeric_limits<double>::quiet_NaN();
  bool random_site = false;
  std::int64_t t0_utc_us = 0;
  int stars = 10;
  double sigma_star_arcsec = 0, sigma_incl_arcsec = 0;
  std::uint64_t seed = defaults::kSeed;
  std::string body;
  // Faults.
  double misidentify_rate = 0.0;  // per star: the tracker reports its nearest neighbour's id
  double tracker_drop = 0, tracker_flip = 0, incl_drop = 0, incl_flip = 0, link_flip = 0;
  double unplug_incl_at_s = -1, unplug_s = 5, stall_tracker_at_s = -1, stall_s = 3;
  double corrupt_command_at_s = -1;
  double fault_rate = 0;  // every emulator fault at once (scripts/soak)
};

// --fault-rate R: every fault of both emulators' wires on at once, R per reply or request and
// R/100 per byte (a reply carries tens to hundreds of bytes), added to the per-byte options.
void enable_every_fault(emu::FaultConfig& f, double rate, bool tracker) {
  if (rate <= 0) return;
  f.drop_byte += rate / 100;
  f.flip_byte += rate / 100;
  f.truncate_reply = f.garbage_reply = f.noise_prefix = f.stall_reply = rate;
  f.ignore_request = f.disconnect_reply = rate;
  if (tracker) f.nak_reply = rate;
}

nlohmann::ordered_json fault_counters_json(const emu::FaultCounters& c) {
  return {{"bytes_dropped", c.bytes_dropped},   {"bytes_flipped", c.bytes_flipped},
          {"replies_truncated", c.replies_truncated}, {"garbage_bursts", c.garbage_bursts},
          {"noise_prefixes", c.noise_prefixes}, {"stalls", c.stalls},
          {"requests_ignored", c.requests_ignored}, {"naks", c.naks},
          {"disconnects", c.disconnects}};
}

std::string dir_of(const std::string& p) {
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? std::string(".") : p.substr(0, slash);
}

std::string self_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  return dir_of(buf);
}

// pass_fd >= 0 becomes the child's fd 3 (the lockstep socket).
pid_t spawn(const std::vector<std::string>& args, int pass_fd = -1) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (pass_fd >= 0) posix_spawn_file_actions_adddup2(&fa, pass_fd, 3);
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

void stop_child(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return;
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

class CommandSender {
 public:
  explicit CommandSender(hal::ISerialPort& port) : port_(port) {}
  void send(std::uint8_t id, const std::uint8_t* payload, std::size_t n, int flip_bit = -1) {
    std::uint8_t wire[protocol::kMaxWireSize];
    const std::size_t k = protocol::encode_frame(id, seq_++, payload, n, wire, sizeof wire);
    if (flip_bit >= 0 && k > 2) wire[(k - 1) / 2] ^= static_cast<std::uint8_t>(1u << (flip_bit % 8));
    pending_.insert(pending_.end(), wire, wire + k);
  }
  // Sequence number of the last frame queued.
  std::uint16_t last_seq() const { return static_cast<std::uint16_t>(seq_ - 1); }
  void flush() {
    std::size_t off = 0;
    hal::write_pending(port_, pending_, off);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(off));
  }

 private:
  hal::ISerialPort& port_;
  std::uint16_t seq_ = 0;
  std::vector<std::uint8_t> pending_;
};

// How the firmware runs, for the first line of the run.
std::string firmware_label(const HilOptions& o, const QemuIcount& icount) {
  if (o.host) return o.real_time ? "host (real time)" : "host (lockstep)";
  if (o.real_time) return "QEMU (real time)";
  return icount.rr_mode.empty() ? "QEMU (icount)" : "QEMU (icount, " + icount.rr_mode + ")";
}

}  // namespace

int run_hil(int argc, char** argv) {
  CLI::App app{"Firmware in the loop: the firmware (QEMU or --host) with emulated sensors over a "
               "simulated site; prints its fix and status lines live, with the error of each fix (a table on "
               "a terminal, JSON lines otherwise)."};
  app.name("dss hil");
  HilOptions o;
  app.add_flag("--host", o.host, "run the host build (dss-firmware-host) instead of QEMU, in lockstep");
  app.add_flag("--real-time", o.real_time,
               "the wall clock: QEMU without -icount, or --host over TCP links instead of in lockstep");
  app.add_option("--step-us", o.step_us, "--host lockstep: simulated time per firmware step")
      ->check(CLI::Range(100, 20000));
  auto* shift = app.add_option("--icount-shift", o.icount_shift,
                               "QEMU: 2^N ns of virtual time per guest instruction (-icount shift=N; "
                               "default 3, with --qemu-record/--qemu-replay 1)")
                    ->check(CLI::Range(0, 10));
  auto* record = app.add_option("--qemu-record", o.qemu_record,
                                "QEMU: record the run (-icount rr=record) into this file");
  auto* replay = app.add_option("--qemu-replay", o.qemu_replay,
                                "QEMU: replay a run recorded with --qemu-record (same options)");
  record->excludes(replay);
  for (auto* q : {shift, record, replay}) q->excludes("--host")->excludes("--real-time");
  app.add_option("--elf", o.elf, "firmware image (default: build/cortex-m7/bin/dss-firmware.elf)");
  app.add_option("--firmware-host", o.firmware_host, "host build (default: beside this dss)");
  app.add_option("--frames", o.frames, "stop after this many FIX frames")->check(CLI::Range(1, 1000000));
  app.add_option("--timeout-s", o.timeout_s, "give up after this long (default 30 + 1.5 s per frame)");
  app.add_option("--raw", o.raw_path, "save the exact bytes the firmware sent on its fix link");
  app.add_option("--nmea", o.nmea_path, "enable the firmware's NMEA output (SET_NMEA) and save its bytes");
  app.add_option("--truth", o.truth_path, "write the simulated site as JSON");
  app.add_option("--storage", o.storage, "settings file of the firmware (default: a fresh temporary file)");
  app.add_option("--board", o.board, "more board options for QEMU's -append (e.g. hang_at_s=8 for dss-firmware-faults.elf)");
  app.add_option("--chunk-delay-us", o.chunk_delay_us, "emulated flash programming time per 32 bytes");
  app.add_option("--pool", o.pool, "frames pooled per fix (SET_BATCH)")->check(CLI::Range(1, 16));
  app.add_flag("--quiet-status", o.quiet_status, "do not print status lines (the table: no status line)");
  app.add_flag("--json", o.json, "JSON lines even on a terminal (default there: the live table)");
  app.add_option("--plot", o.plot_path, "draw the fixes, the truth and their 3-sigma ellipses into this PNG at the end");
  SiteOptions site_options(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
  auto* random_site = app.add_flag("--random-site", o.random_site,
                                   "draw the site from --seed (latitude within +-53 deg)");
  for (const auto& name : {"--lat-deg", "--lon-deg", "--h-m", "--site"}) random_site->excludes(name);
  add_body_option(app, o.body, kBodiesWithModels);
  app.add_option("--heading-deg", o.heading_deg, "azimuth of the inclinometer x axis (default: random)");
  app.add_option("--beta-deg", o.beta_deg, "inclinometer tilt beta")->check(CLI::Range(-20.0, 20.0));
  app.add_option("--gamma-deg", o.gamma_deg, "inclinometer tilt gamma")->check(CLI::Range(-20.0, 20.0));
  Epoch epoch;
  add_epoch_option(app, epoch);
  app.add_option("--t0-utc-us", o.t0_utc_us, "the same as --epoch, in us since 1970 (UTC)")
      ->excludes(epoch.option);
  app.add_option("--stars", o.stars, "stars per tracker frame")->check(CLI::Range(3, 64));
  Noise noise;
  add_noise_options(app, noise);
  add_seed_option(app, o.seed);
  app.add_option("--misidentify-rate", o.misidentify_rate,
                 "tracker: probability a star's id is replaced by its nearest catalog neighbour's")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--tracker-drop", o.tracker_drop, "tracker link: probability a byte is dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--tracker-flip", o.tracker_flip, "tracker link: probability a byte has a bit flipped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--incl-drop", o.incl_drop, "inclinometer link: probability a byte is dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--incl-flip", o.incl_flip, "inclinometer link: probability a byte has a bit flipped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--link-flip", o.link_flip, "fix link: probability a byte reaches the decoder with a bit flipped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--unplug-incl-at-s", o.unplug_incl_at_s, "unplug the inclinometer at this time");
  app.add_option("--unplug-s", o.unplug_s, "for this long")->check(CLI::Range(0.0, 600.0));
  app.add_option("--stall-tracker-at-s", o.stall_tracker_at_s, "stall the tracker at this time");
  app.add_option("--stall-s", o.stall_s, "for this long")->check(CLI::Range(0.0, 600.0));
  app.add_option("--corrupt-command-at-s", o.corrupt_command_at_s,
                 "send a SET_CALIBRATION with a flipped bit at this time, then GET_SETTINGS");
  app.add_option("--fault-rate", o.fault_rate,
                 "every emulator fault at once: this probability per reply/request, 1/100 of it per byte")
      ->check(CLI::Range(0.0, 0.1));
  app.get_formatter()->column_width(36);
  CLI11_PARSE(app, argc, argv);
  std::string error;
  if (!site_options.resolve(error)) {
    std::fprintf(stderr, "dss hil: %s\n", error.c_str());
    return 2;
  }
  o.lat_deg = site_options.site.lat_deg;
  o.lon_deg = site_options.site.lon_deg;
  o.h_m = site_options.site.h_m;
  if (o.h_m < protocol::kMinBodyHeightM || o.h_m > protocol::kMaxBodyHeightM) {
    std::fprintf(stderr, "dss hil: --h-m %g is outside the firmware's height range [%g, %g] m (SET_BODY)\n",
                 o.h_m, protocol::kMinBodyHeightM, protocol::kMaxBodyHeightM);
    return 2;
  }
  if (app.count("--t0-utc-us") == 0) o.t0_utc_us = epoch.utc.t_utc_us;
  o.sigma_star_arcsec = noise.sigma_star_arcsec;
  o.sigma_incl_arcsec = noise.sigma_incl_arcsec;
  FixPlot plot(o.plot_path);
  if (std::string why; plot.wanted() && !plot.check(why)) {
    std::fprintf(stderr, "dss hil: %s\n", why.c_str());
    return 2;
  }

  // The scene. Off the Earth --lat-deg is planetocentric (docs/bodies.md); the scene and the sky
  // stand on the surface normal, the planetographic latitude.
  astro::BodyId body_id = astro::BodyId::kEarth;
  astro::body_from_name(o.body, body_id);
  const astro::Body& body = astro::body(body_id);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double random_lat_deg = std::asin(1.6 * u01(rng) - 0.8) * kDegPerRad;
  const double random_lon_deg = 360.0 * u01(rng) - 180.0;
  if (o.random_site) o.lat_deg = random_lat_deg, o.lon_deg = random_lon_deg, o.h_m = 0.0;
  if (std::isnan(o.heading_deg)) o.heading_deg = 360.0 * u01(rng);
  const double normal_lat_deg =
      body.planetocentric_latitude
          ? astro::planetographic_from_planetocentric_rad(body.surface, o.lat_deg * kRadPerDeg, o.h_m) * kDegPerRad
          : o.lat_deg;
  emu::SceneConfig sc;
  sc.lat_deg = normal_lat_deg;
  sc.lon_deg = o.lon_deg;
  sc.heading_deg = o.heading_deg;
  sc.beta_deg = o.beta_deg;
  sc.gamma_deg = o.gamma_deg;
  sc.t0_utc_us = o.t0_utc_us;
  sc.n_stars = o.stars;
  sc.sigma_star_arcsec = o.sigma_star_arcsec;
  sc.sigma_incl_arcsec = o.sigma_incl_arcsec;
  sc.seed = o.seed;
  hil::RealSkyConfig sky;
  sky.mag_limit = DSS_FIRMWARE_CATALOG_VMAX;
  sky.max_stars = o.stars;
  sky.sigma_star_rad = o.sigma_star_arcsec * kRadPerArcsec;
  sky.body = body_id;
  const double lat_rad = normal_lat_deg * kRadPerDeg, lon_rad = o.lon_deg * kRadPerDeg;
  emu::SceneModel scene(sc, std::make_unique<hil::RealSkySource>(sky, lat_rad, lon_rad, o.h_m,
                                                                     o.misidentify_rate));
  emu::St16Device tracker_dev(scene);
  emu::TiltDevice tilt_dev(scene);
  if (!o.truth_path.empty()) {
    std::ofstream t(o.truth_path);
    t << nlohmann::json{{"lat_deg", o.lat_deg}, {"lon_deg", o.lon_deg}, {"h_m", o.h_m}, {"body", o.body}}.dump() << "\n";
    if (!t) {
      std::fprintf(stderr, "dss hil: cannot write %s\n", o.truth_path.c_str());
      return 1;
    }
  }

  // The links: we listen, the firmware connects.
  const bool want_nmea = !o.nmea_path.empty();
  if (want_nmea && !protocol::nmea::allowed_on(o.body)) {
    std::fprintf(stderr, "dss hil: --nmea: NMEA 0183 is a terrestrial format, refused on %s\n", o.body.c_str());
    return 2;
  }
  const bool lockstep = o.host && !o.real_time;
  // QEMU on its instruction count, the emulators on QEMU's virtual clock (docs/hil.md, "QEMU time").
  const bool qemu_paced = !o.host && !o.real_time;
  const bool qemu_rr = !o.qemu_record.empty() || !o.qemu_replay.empty();
  // Recorded serial input is lost less at a slower virtual clock (docs/faults.md, "Lockstep
  // time"); a replay must use the recording's shift, so both default to the same.
  if (qemu_rr && app.count("--icount-shift") == 0) o.icount_shift = kRecordIcountShift;
  if (qemu_rr && !o.storage.empty()) {
    // The settings file is read through semihosting, which QEMU does not record: a replay must
    // start from the same (fresh) file as its recording.
    std::fprintf(stderr, "dss hil: --qemu-record/--qemu-replay use a fresh settings file; --storage is refused\n");
    return 2;
  }
  if ((o.qemu_record + o.qemu_replay).find(',') != std::string::npos) {
    std::fprintf(stderr, "dss hil: --qemu-record/--qemu-replay: a file name with a comma cannot go into -icount\n");
    return 2;
  }
  if (!o.qemu_replay.empty() && ::access(o.qemu_replay.c_str(), R_OK) != 0) {
    std::fprintf(stderr, "dss hil: --qemu-replay: cannot read %s\n", o.qemu_replay.c_str());
    return 2;
  }
  hal::posix::TcpServerPort link, tracker_port, incl_port, nmea_port;
  if (!lockstep && (link.listen(0) != hal::IoStatus::kOk || tracker_port.listen(0) != hal::IoStatus::kOk ||
                    incl_port.listen(0) != hal::IoStatus::kOk ||
                    (want_nmea && nmea_port.listen(0) != hal::IoStatus::kOk))) {
    std::fprintf(stderr, "dss hil: cannot listen on 127.0.0.1\n");
    return 1;
  }
  HilLockstep lock(o.step_us);
  if (lockstep && !lock.open()) {
    std::fprintf(stderr, "dss hil: cannot create the lockstep socket\n");
    return 1;
  }
  using hal::posix::kLockInclinometer, hal::posix::kLockLink, hal::posix::kLockNmea, hal::posix::kLockTracker;
  hal::SerialPortAdapter<hal::posix::TcpServerPort> tracker_tcp(tracker_port), incl_tcp(incl_port), link_tcp(link),
      nmea_tcp(nmea_port);
  // Recording: every byte into QEMU goes alone, record_gap_us of its clock after the one before:
  // 50 << shift µs (100 µs at the recording's shift 1, 400 µs at shift 3), the spacings measured
  // to keep most bytes (docs/faults.md, "Lockstep time").
  const std::uint64_t record_gap_us = 50ull << o.icount_shift;
  const bool paced_input = !o.qemu_record.empty();
  PacedPort tracker_paced(tracker_tcp, record_gap_us), incl_paced(incl_tcp, record_gap_us),
      link_paced(link_tcp, record_gap_us);
  hal::ISerialPort& tracker_if = lockstep ? lock.port(kLockTracker)
                                : paced_input ? static_cast<hal::ISerialPort&>(tracker_paced) : tracker_tcp;
  hal::ISerialPort& incl_if = lockstep ? lock.port(kLockInclinometer)
                             : paced_input ? static_cast<hal::ISerialPort&>(incl_paced) : incl_tcp;
  hal::ISerialPort& link_if = lockstep ? lock.port(kLockLink)
                             : paced_input ? static_cast<hal::ISerialPort&>(link_paced) : link_tcp;
  hal::ISerialPort& nmea_if = lockstep ? lock.port(kLockNmea) : nmea_tcp;
  emu::FaultConfig tf, inf;
  tf.drop_byte = o.tracker_drop;
  tf.flip_byte = o.tracker_flip;
  tf.seed = o.seed * 3 + 1;
  inf.drop_byte = o.incl_drop;
  inf.flip_byte = o.incl_flip;
  inf.seed = o.seed * 3 + 2;
  enable_every_fault(tf, o.fault_rate, true);
  enable_every_fault(inf, o.fault_rate, false);
  emu::Runner tracker_run(tracker_dev, tracker_if, tf);
  emu::Runner incl_run(tilt_dev, incl_if, inf);
  tracker_run.hang_up = [&] {
    tracker_paced.clear();
    lockstep ? lock.hang_up(kLockTracker) : tracker_port.drop_client();
  };
  incl_run.hang_up = [&] {
    incl_paced.clear();
    lockstep ? lock.hang_up(kLockInclinometer) : incl_port.drop_client();
  };

  // A fresh settings file (unless --storage) and QEMU's QMP socket go in a temporary directory.
  std::string tmpdir;
  const bool own_storage = o.storage.empty();
  if (own_storage || qemu_paced) {
    char tmpl[] = "/tmp/dss-hil-XXXXXX";
    if (!::mkdtemp(tmpl)) {
      std::fprintf(stderr, "dss hil: cannot create a temporary directory\n");
      return 1;
    }
    tmpdir = tmpl;
    if (own_storage) o.storage = tmpdir + "/settings.bin";
  }
  QemuIcount icount;
  const std::string bin = self_dir();
  std::vector<std::string> cmd;
  auto tcp = [](std::uint16_t p) { return "tcp:127.0.0.1:" + std::to_string(p); };
  if (o.host) {
    if (o.firmware_host.empty()) o.firmware_host = bin + "/dss-firmware-host";
    if (lockstep) {
      cmd = {o.firmware_host, "--lockstep-fd", "3", "--storage", o.storage};
    } else {
      cmd = {o.firmware_host, "--tracker", tcp(tracker_port.port()), "--inclinometer", tcp(incl_port.port()),
             "--link", tcp(link.port()), "--storage", o.storage};
      if (want_nmea) cmd.insert(cmd.end(), {"--nmea", tcp(nmea_port.port())});
    }
  } else {
    if (o.elf.empty()) o.elf = bin + "/../../cortex-m7/bin/dss-firmware.elf";
    if (::access(o.elf.c_str(), R_OK) != 0) {
      std::fprintf(stderr, "dss hil: no firmware image at %s (cmake --preset cortex-m7 && cmake --build build/cortex-m7)\n",
                   o.elf.c_str());
      return 1;
    }
    cmd = {"qemu-system-arm", "-M", "mps2-an500", "-display", "none", "-monitor", "none",
           "-semihosting-config", "enable=on,target=native", "-kernel", o.elf,
           "-serial", tcp(link.port()) + ",nodelay=on",
           "-serial", tcp(tracker_port.port()) + ",nodelay=on,reconnect=1",
           "-serial", tcp(incl_port.port()) + ",nodelay=on,reconnect=1",
           "-append", "storage=" + o.storage + " chunk_delay_us=" + std::to_string(o.chunk_delay_us) +
                     (o.board.empty() ? "" : " " + o.board)};
    if (want_nmea) cmd.insert(cmd.end(), {"-serial", tcp(nmea_port.port()) + ",nodelay=on,reconnect=1"});
    if (qemu_paced) {
      icount.shift = o.icount_shift;
      icount.rr_mode = !o.qemu_record.empty() ? "record" : !o.qemu_replay.empty() ? "replay" : "";
      icount.rr_file = !o.qemu_record.empty() ? o.qemu_record : o.qemu_replay;
      icount.qmp_socket = tmpdir + "/qmp.sock";
      const auto args = icount.qemu_args();
      cmd.insert(cmd.end(), args.begin(), args.end());
    }
  }
  std::signal(SIGPIPE, SIG_IGN);
  // Ctrl-C ends the run with its summary and plot (the firmware, in the same process group,
  // is stopped by it too).
  catch_interrupts();
  const pid_t child = spawn(cmd, lockstep ? lock.firmware_fd() : -1);
  lock.firmware_started();
  if (child <= 0) {
    std::fprintf(stderr, "dss hil: cannot start %s\n", cmd[0].c_str());
    return 1;
  }
  QemuClock qemu_clock;
  if (qemu_paced) {
    // QEMU starts paused: its clock and the emulators' start together when it is let run.
    std::string why;
    if (!qemu_clock.connect(icount.qmp_socket, icount.shift, kQmpConnectTimeoutMs, why) || !qemu_clock.start(why)) {
      std::fprintf(stderr, "dss hil: %s\n", why.c_str());
      stop_child(child);
      return 1;
    }
  }
  std::fprintf(stderr, "dss hil: %s firmware, %s site lat %.6f lon %.6f deg, heading %.1f deg, %d stars, "
               "sigma %.1f\"/%.1f\"\n", firmware_label(o, icount).c_str(), o.body.c_str(), o.lat_deg, o.lon_deg, o.heading_deg,
               o.stars, o.sigma_star_arcsec, o.sigma_incl_arcsec);

  std::FILE* raw = o.raw_path.empty() ? nullptr : std::fopen(o.raw_path.c_str(), "wb");
  if (!o.raw_path.empty() && !raw) {
    std::fprintf(stderr, "dss hil: cannot write %s\n", o.raw_path.c_str());
    stop_child(child);
    return 1;
  }
  std::FILE* nmea = want_nmea ? std::fopen(o.nmea_path.c_str(), "wb") : nullptr;
  if (want_nmea && !nmea) {
    std::fprintf(stderr, "dss hil: cannot write %s\n", o.nmea_path.c_str());
    stop_child(child);
    return 1;
  }
  const Truth truth{o.lat_deg, o.lon_deg, o.h_m};
  LiveOutput out(stdout, "dss hil", {.json = o.json, .quiet_status = o.quiet_status});
  FixSummary summary;
  // Settings read-backs wanted and seen: one after the configuration, one after the corrupted
  // command; asked again every second while the reply is lost on a faulty link.
  int settings_wanted = 0, settings_seen = 0;
  // The firmware's UTC lags the sensors' by at most SET_TIME's round trip (from sending it to its
  // ACK): a round trip longer than kTimeSyncMaxRoundTripUs (the command link's bytes waited
  // somewhere, e.g. in QEMU's chardev before the firmware ran) sends SET_TIME again.
  constexpr std::uint64_t kTimeSyncMaxRoundTripUs = 50'000;
  constexpr int kTimeSyncMaxTries = 10;
  // QEMU's virtual clock runs at a fraction of the wall clock's rate (about 1/2 at shift 3 on an
  // idle 2-core host, less under load): the wall-clock limit allows for a slow host.
  constexpr double kQemuWallTimeoutFactor = 10.0;
  const hal::posix::PosixClock wall_clock;
  // Lockstep: the simulated clock; QEMU with -icount: its virtual clock, read once per pass of the
  // loop. Every time below (fault schedule, timeouts, SET_TIME) is on that clock.
  std::uint64_t qemu_now_us = 0;
  const auto clock_now_us = [&] {
    return lockstep ? lock.now_us() : qemu_paced ? qemu_now_us : wall_clock.now_us();
  };
  const auto refresh_clock = [&] {
    if (qemu_paced) qemu_now_us = qemu_clock.now_us();
  };
  refresh_clock();
  const std::uint64_t wall_start_us = wall_clock.now_us();
  bool firmware_heard = false, time_again = false;
  // QEMU paced: the sensors start answering at kQemuSensorsStartUs of QEMU's clock, once the
  // configuration is acknowledged. How long the configuration takes to get in depends on the
  // host (the UARTs fill at its pace), so without a fixed start whether the first tracker frame
  // meets the uploaded calibration, or an inclinometer sample, would too; the firmware's request
  // cycles (300 and 500 ms deadlines) are in a known phase then.
  constexpr std::uint64_t kQemuSensorsStartUs = 500'000;
  bool configured = false, config_acked = !qemu_paced;
  std::uint16_t config_last_seq = 0;
  std::uint64_t config_sent_us = 0;
  constexpr std::uint64_t kConfigAckWaitUs = 2'000'000;
  int time_tries = 0;
  std::uint64_t time_sent_us = 0;
  host::FrameStreamDecoder decoder(
      [&](const nlohmann::ordered_json& line) {
        nlohmann::ordered_json j = line;
        firmware_heard = true;
        if (configured && (j["type"] == "ack" || j["type"] == "nak") && j.contains("command_seq") &&
            j["command_seq"] == config_last_seq)
          config_acked = true;
        if (j["type"] == "ack" && j["command"] == protocol::kCmdSetTime && time_sent_us != 0) {
          const std::uint64_t rtt_us = clock_now_us() - time_sent_us;
          time_again = rtt_us > kTimeSyncMaxRoundTripUs && time_tries < kTimeSyncMaxTries;
          char msg[80];
          std::snprintf(msg, sizeof msg, "SET_TIME acknowledged after %.1f ms%s",
                        static_cast<double>(rtt_us) * 1e-3, time_again ? ": sent again" : "");
          out.error(msg);
          time_sent_us = 0;
        }
        if (j["type"] == "fix") {
          add_error_against_truth(j, truth, body.surface);
          summary.add(j);
          if (plot.wanted()) plot.add(j);
        } else if (j["type"] == "settings") {
          ++settings_seen;
        }
        out.emit(j);
      },
      [&](std::uint64_t offset, const std::string& what) {
        out.error("fix link, byte " + std::to_string(offset) + ": " + what);
      });

  CommandSender commands(link_if);
  const std::uint64_t t_start = clock_now_us();
  const double timeout_s = o.timeout_s > 0 ? o.timeout_s : 30.0 + 1.5 * o.frames;
  bool corrupted = false;
  int asks = 0;
  std::uint64_t corrupt_sent_us = 0, last_ask_us = 0;
  std::mt19937_64 link_rng(o.seed * 3 + 3);
  std::uniform_real_distribution<double> link_u(0.0, 1.0);
  int rc = 0;
  while (summary.fixes() < o.frames) {
    if (interrupted()) {
      out.error("interrupted after " + std::to_string(summary.fixes()) + " of " + std::to_string(o.frames) + " fixes");
      rc = 130;  // the shell's status for a run ended by SIGINT
      break;
    }
    refresh_clock();
    const std::uint64_t now = clock_now_us();
    const double t_s = static_cast<double>(now - t_start) * 1e-6;
    // QEMU's clock stands still while the host does not run it: give up on the wall clock too.
    const double wall_s = static_cast<double>(wall_clock.now_us() - wall_start_us) * 1e-6;
    if (t_s > timeout_s || (qemu_paced && wall_s > kQemuWallTimeoutFactor * timeout_s)) {
      out.error("timeout after " + std::to_string(static_cast<long>(t_s)) + " s with " +
                std::to_string(summary.fixes()) + " of " + std::to_string(o.frames) + " fixes");
      rc = 1;
      break;
    }
    int st = 0;
    if (::waitpid(child, &st, WNOHANG) == child) {
      out.error("the firmware exited (status " + std::to_string(st) + ") after " +
                std::to_string(summary.fixes()) + " fixes");
      rc = 1;
      break;
    }
    const bool incl_unplugged = o.unplug_incl_at_s >= 0 && t_s >= o.unplug_incl_at_s &&
                                t_s < o.unplug_incl_at_s + o.unplug_s;
    const bool tracker_stalled = o.stall_tracker_at_s >= 0 && t_s >= o.stall_tracker_at_s &&
                                 t_s < o.stall_tracker_at_s + o.stall_s;
    const bool sensors_on = config_acked && (!qemu_paced || now >= kQemuSensorsStartUs);
    if (!tracker_stalled && sensors_on) tracker_run.step(now);  // stalled: requests wait, replies come late
    if (!sensors_on) {
      // Not yet answering: the requests wait in the link.
    } else if (incl_unplugged) {
      std::uint8_t sink[256];
      while (incl_if.read(sink).count > 0) {  // an unplugged unit hears nothing, says nothing
      }
    } else {
      incl_run.step(now);
    }
    std::uint8_t buf[1024];
    for (;;) {
      const hal::IoResult r = link_if.read(buf);
      if (!r.ok() || r.count == 0) break;
      if (raw) std::fwrite(buf, 1, r.count, raw);
      if (o.link_flip > 0) {
        for (std::size_t i = 0; i < r.count; ++i)
          if (link_u(link_rng) < o.link_flip) buf[i] ^= static_cast<std::uint8_t>(1u << (link_rng() % 8));
      }
      decoder.push(buf, r.count);
    }
    for (;;) {
      const hal::IoResult r = nmea_if.read(buf);
      if (!r.ok() || r.count == 0) break;
      if (nmea) std::fwrite(buf, 1, r.count, nmea);
    }
    // Configured once the firmware has spoken (its first STATUS): bytes sent before it runs wait
    // in QEMU's chardev, and a SET_TIME read late would set its clock late by that wait.
    if (!configured && (lockstep || link.has_client()) && firmware_heard) {
      configured = true;
      std::uint8_t p[protocol::kMaxPayload];
      // The tracker's UTC now (its clock starts at t0 with its first byte, or here).
      protocol::encode_set_time(tracker_dev.utc_us(now, sc.t0_utc_us), p, sizeof p);
      commands.send(protocol::kCmdSetTime, p, 8);
      time_sent_us = now;
      ++time_tries;
      // The firmware's noise model needs sigma > 0: a noise-free scene is modelled at its minimum.
      const double sigma_min = noise_range_arcsec().firmware_min;
      protocol::NoiseSettings model{std::max(o.sigma_star_arcsec, sigma_min),
                                    std::max(o.sigma_incl_arcsec, sigma_min)};
      commands.send(protocol::kCmdSetNoise, p, protocol::encode_group(model, p, sizeof p));
      // The emulated unit has no calibration errors: upload that (exact) calibration.
      commands.send(protocol::kCmdSetCalibration, p, protocol::encode_group(protocol::CalibrationSettings{}, p, sizeof p));
      protocol::BatchSettings batch;
      batch.frames_per_fix = static_cast<std::uint8_t>(o.pool);
      commands.send(protocol::kCmdSetBatch, p, protocol::encode_group(batch, p, sizeof p));
      // The body and the site's height (docs/bodies.md), before anything that depends on them.
      const protocol::BodySettings body_settings{static_cast<std::uint8_t>(body_id), o.h_m};
      commands.send(protocol::kCmdSetBody, p, protocol::encode_group(body_settings, p, sizeof p));
      if (want_nmea) {
        protocol::NmeaSettings nm;
        nm.enabled = 1;
        commands.send(protocol::kCmdSetNmea, p, protocol::encode_group(nm, p, sizeof p));
      }
      settings_wanted = 1;
      config_last_seq = commands.last_seq();
      config_sent_us = now;
    }
    // A configuration whose last reply was lost on the way: the sensors answer anyway.
    if (configured && !config_acked && now - config_sent_us > kConfigAckWaitUs) config_acked = true;
    if (time_again) {
      time_again = false;
      ++time_tries;
      std::uint8_t p[8];
      protocol::encode_set_time(tracker_dev.utc_us(now, sc.t0_utc_us), p, sizeof p);
      commands.send(protocol::kCmdSetTime, p, 8);
      time_sent_us = now;
    }
    if (configured && !corrupted && o.corrupt_command_at_s >= 0 && t_s >= o.corrupt_command_at_s) {
      corrupted = true;
      corrupt_sent_us = now;
      settings_wanted = settings_seen + 1;
      protocol::CalibrationSettings bad;
      bad.dt_s = 5.0;  // in range: only the corruption may stop it
      std::uint8_t p[protocol::kMaxPayload];
      commands.send(protocol::kCmdSetCalibration, p, protocol::encode_group(bad, p, sizeof p),
                    static_cast<int>(o.seed % 8));
    }
    if (settings_seen < settings_wanted && asks < 20 && now - last_ask_us > 1'000'000 &&
        (!corrupted || now - corrupt_sent_us > 500'000)) {
      ++asks;
      last_ask_us = now;
      commands.send(protocol::kCmdGetSettings, nullptr, 0);
    }
    commands.flush();
    if (paced_input) {
      tracker_paced.pump(now);
      incl_paced.pump(now);
      link_paced.pump(now);
    }
    if (!lockstep) {
      ::usleep(200);
    } else if (const auto step = lock.step(); step != hal::posix::LockstepStatus::kOk) {
      out.error(step == hal::posix::LockstepStatus::kTimeout ? "the firmware did not finish a step (hung)"
                                                           : "the lockstep link to the firmware failed");
      rc = 1;
      break;
    }
  }
  out.freeze();  // QEMU says it was stopped
  lock.close();  // lockstep: the firmware sees the end of the run and exits
  stop_child(child);
  decoder.finish();  // a frame cut by the stop is reported, not dropped unseen
  if (raw) std::fclose(raw);
  if (nmea) std::fclose(nmea);
  out.finish(summary);
  if (!tmpdir.empty()) {
    if (own_storage) std::remove(o.storage.c_str());
    if (!icount.qmp_socket.empty()) std::remove(icount.qmp_socket.c_str());
    ::rmdir(tmpdir.c_str());
  }
  std::fprintf(stderr,
               "dss hil: %d fixes, %d valid, %d within 3 sigma; RMS error %.1f m; %llu bad frames on the "
               "fix link; tracker faults: %u dropped, %u flipped; inclinometer: %u dropped, %u flipped\n",
               summary.fixes(), summary.valid(), summary.within_3_sigma(), summary.rms_error_m(),
               static_cast<unsigned long long>(decoder.bad_frames()), tracker_run.faults().bytes_dropped,
               tracker_run.faults().bytes_flipped, incl_run.faults().bytes_dropped,
               incl_run.faults().bytes_flipped);
  if (o.fault_rate > 0)  // every injected fault, for the soak's accounting (scripts/soak)
    std::fprintf(stderr, "dss hil: injected %s\n",
                 nlohmann::ordered_json{{"tracker", fault_counters_json(tracker_run.faults())},
                                        {"inclinometer", fault_counters_json(incl_run.faults())},
                                        {"merged_hang_ups", {{"tracker", lock.merged_hang_ups(kLockTracker)},
                                                             {"inclinometer", lock.merged_hang_ups(kLockInclinometer)}}}}
                     .dump()
                     .c_str());
  if (std::string why; plot.wanted() && !plot.write(truth, summary.text(), why)) {
    std::fprintf(stderr, "dss hil: %s\n", why.c_str());
    return 1;
  }
  return rc;
}

}  // namespace dss::tools
