// Drivers against the emulators over real pseudo-terminals (and TCP), emulator on its own thread,
// with and without injected wire faults. Every reading either arrives intact (equal to one the
// emulator sent, in order) or is reported lost: requests == delivered + lost (+1 in flight).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <thread>

#include "emulators/runner.hpp"
#include "emulators/st16_device.hpp"
#include "emulators/tilt_device.hpp"
#include "hal/posix/pty_pair.hpp"
#include "hal/posix/tcp_port.hpp"
#include "hal/posix/tty_port.hpp"
#include "st16rt/st16rt_driver.hpp"
#include "tufftilt/d801_driver.hpp"

namespace dss {
namespace {

using hal::posix::PosixClock;
using hal::posix::PtyMaster;
using hal::posix::TtyPort;

// Runs an emulator on a thread for the lifetime of the object.
class EmulatorThread {
 public:
  EmulatorThread(emu::Device& dev, hal::ISerialPort& port, const emu::FaultConfig& f,
                 std::function<void()> hang_up = nullptr)
      : runner_(dev, port, f) {
    runner_.hang_up = std::move(hang_up);
    thread_ = std::thread([this] { runner_.run(stop_, 100); });
  }
  ~EmulatorThread() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const emu::FaultCounters& faults() const { return runner_.faults(); }

 private:
  emu::Runner runner_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Polls `drv` until `requests` readings were asked for and settled, or the wall-clock limit.
template <typename Driver, typename OnEvent>
void drive(Driver& drv, std::uint32_t requests, double limit_s, OnEvent&& on_event) {
  const PosixClock clock;
  const std::uint64_t end = clock.now_us() + static_cast<std::uint64_t>(limit_s * 1e6);
  while (clock.now_us() < end) {
    on_event(drv.poll(clock.now_us()));
    const auto c = drv.counters();
    if (c.requests >= requests && !drv.busy()) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

struct TiltRun {
  std::uint32_t delivered = 0, lost = 0, mismatched = 0;
  tufftilt::D801DriverCounters counters;
  std::uint32_t sent = 0;
  emu::FaultCounters faults;
};

TiltRun run_tilt(const emu::FaultConfig& faults, std::uint32_t requests) {
  PtyMaster master;
  EXPECT_EQ(master.open(), hal::IoStatus::kOk);
  emu::SceneConfig sc;
  sc.temp_drift_c_per_s = 0.5;
  emu::SceneModel scene(sc);
  emu::TiltDevice dev(scene);
  dev.latency_us = 1000;
  hal::SerialPortAdapter<PtyMaster> mport(master);
  TtyPort port;
  EXPECT_EQ(port.open(master.slave_path(), hal::line_8n1(tufftilt::wire::kBaud)), hal::IoStatus::kOk);
  tufftilt::D801Config cfg;
  cfg.period_us = 3000;
  cfg.timeout_us = 30'000;
  cfg.startup_gap_us = 20'000;
  tufftilt::D801Driver<TtyPort> drv(port, cfg);
  TiltRun run;
  std::vector<tufftilt::D801Reading> got;
  {
    EmulatorThread emu_thread(dev, mport, faults);
    drive(drv, requests, 30.0, [&](tufftilt::D801DriverEvent e) {
      if (e == tufftilt::D801DriverEvent::kLost) ++run.lost;
      if (e == tufftilt::D801DriverEvent::kReading) got.push_back(drv.reading());
    });
    emu_thread.stop();
    run.faults = emu_thread.faults();
  }
  // After the join: every delivered reading must be one the emulator sent, in order.
  run.delivered = static_cast<std::uint32_t>(got.size());
  std::size_t cursor = 0;
  for (const auto& r : got) {
    bool found = false;
    while (cursor < dev.sent_log.size()) {
      const emu::SentTilt& s = dev.sent_log[cursor++];
      if (s.x_deg == r.x_deg && s.y_deg == r.y_deg && s.temp_c == r.temp_c) {
        found = true;
        break;
      }
    }
    if (!found) ++run.mismatched;
  }
  run.counters = drv.counters();
  run.sent = dev.readings_sent;
  EXPECT_EQ(run.counters.requests, run.counters.readings + run.counters.lost + (drv.busy() ? 1u : 0u));
  EXPECT_EQ(run.delivered, run.counters.readings);
  EXPECT_EQ(run.lost, run.counters.lost);
  return run;
}

TEST(TiltOverPty, CleanLinkDeliversEveryReadingIntact) {
  const TiltRun r = run_tilt({}, 150);
  EXPECT_EQ(r.counters.requests, 150u);
  EXPECT_EQ(r.delivered, 150u);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.mismatched, 0u);
  EXPECT_EQ(r.counters.line.checksum_errors + r.counters.line.format_errors + r.counters.timeouts, 0u);
}

TEST(TiltOverPty, FaultyLinkLosesOnlyWhatItReports) {
  emu::FaultConfig f;
  f.drop_byte = 0.003;
  f.flip_byte = 0.003;
  f.truncate_reply = 0.04;
  f.garbage_reply = 0.05;
  f.stall_reply = 0.02;
  f.stall_us = 50'000;  // beyond the driver's timeout: a late reply
  f.ignore_request = 0.03;
  f.seed = 11;
  const TiltRun r = run_tilt(f, 300);
  EXPECT_EQ(r.counters.requests, 300u);
  EXPECT_EQ(r.mismatched, 0u);  // nothing wrong was ever delivered
  EXPECT_EQ(r.delivered + r.lost, 300u);
  EXPECT_GT(r.delivered, 270u);  // retries recover most faults
  // The faults were seen and counted by the driver.
  EXPECT_GT(r.counters.retries, 10u);
  EXPECT_GT(r.counters.timeouts, 0u);
  EXPECT_GT(r.counters.line.checksum_errors + r.counters.line.format_errors + r.counters.line.garbage_lines, 10u);
  EXPECT_GT(r.faults.bytes_flipped + r.faults.bytes_dropped, 10u);
  std::printf("tilt faulty link: %u requests, %u delivered intact, %u reported lost, %u retries, "
              "%u timeouts, %u checksum, %u format, %u garbage lines, %u unsolicited\n",
              r.counters.requests, r.delivered, r.lost, r.counters.retries, r.counters.timeouts,
              r.counters.line.checksum_errors, r.counters.line.format_errors,
              r.counters.line.garbage_lines, r.counters.unsolicited);
}

struct St16Run {
  std::uint32_t delivered = 0, lost = 0, mismatched = 0;
  st16rt::St16Counters counters;
};

template <typename Port>
St16Run run_st16(Port& port, emu::St16Device& dev, hal::ISerialPort& mport, const emu::FaultConfig& f,
                 std::uint32_t requests, std::function<void()> hang_up = nullptr) {
  st16rt::St16Config cfg;
  cfg.period_us = 5000;
  cfg.timeout_us = 40'000;
  cfg.max_retries = 3;
  st16rt::St16Driver<Port> drv(port, cfg);
  St16Run run;
  std::vector<st16rt::TrackerResult> got;
  {
    EmulatorThread emu_thread(dev, mport, f, std::move(hang_up));
    drive(drv, requests, 40.0, [&](st16rt::St16Event e) {
      if (e == st16rt::St16Event::kLost) ++run.lost;
      if (e == st16rt::St16Event::kResult) got.push_back(drv.result());
    });
  }
  run.delivered = static_cast<std::uint32_t>(got.size());
  std::size_t cursor = 0;
  for (const auto& r : got) {
    bool found = false;
    while (cursor < dev.sent_log.size()) {
      const auto& s = dev.sent_log[cursor++];
      if (s.frame_counter != r.frame_counter) continue;
      found = s.n_stars == r.n_stars && s.q_si == r.q_si && s.t_exposure_us == r.t_exposure_us;
      for (std::size_t i = 0; found && i < r.n_stars; ++i)
        for (int k = 0; k < 3; ++k)
          found = found && s.stars[i].id == r.stars[i].id &&
                  std::abs(s.stars[i].v_s[k] - r.stars[i].v_s[k]) < 1e-7;
      break;
    }
    if (!found) ++run.mismatched;
  }
  run.counters = drv.counters();
  EXPECT_EQ(run.counters.requests, run.counters.results + run.counters.lost + (drv.busy() ? 1u : 0u));
  EXPECT_EQ(run.delivered, run.counters.results);
  EXPECT_EQ(run.lost, run.counters.lost);
  return run;
}

TEST(St16OverPty, CleanLinkDeliversEveryResultIntact) {
  PtyMaster master;
  ASSERT_EQ(master.open(), hal::IoStatus::kOk);
  emu::SceneConfig sc;
  sc.n_stars = 30;
  emu::SceneModel scene(sc);
  emu::St16Device dev(scene);
  dev.latency_us = 1000;
  hal::SerialPortAdapter<PtyMaster> mport(master);
  TtyPort port;
  ASSERT_EQ(port.open(master.slave_path(), hal::line_8n1(st16rt::wire::kBaud)), hal::IoStatus::kOk);
  const St16Run r = run_st16(port, dev, mport, {}, 100);
  EXPECT_EQ(r.delivered, 100u);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.mismatched, 0u);
  EXPECT_EQ(r.counters.link.failures() + r.counters.timeouts, 0u);
}

TEST(St16OverPty, FaultyLinkLosesOnlyWhatItReports) {
  PtyMaster master;
  ASSERT_EQ(master.open(), hal::IoStatus::kOk);
  emu::SceneConfig sc;
  sc.n_stars = 20;
  emu::SceneModel scene(sc);
  emu::St16Device dev(scene);
  dev.latency_us = 1000;
  hal::SerialPortAdapter<PtyMaster> mport(master);
  TtyPort port;
  ASSERT_EQ(port.open(master.slave_path(), hal::line_8n1(st16rt::wire::kBaud)), hal::IoStatus::kOk);
  emu::FaultConfig f;
  f.drop_byte = 0.0005;
  f.flip_byte = 0.0005;
  f.truncate_reply = 0.04;
  f.garbage_reply = 0.05;
  f.stall_reply = 0.02;
  f.stall_us = 60'000;
  f.ignore_request = 0.03;
  f.nak_reply = 0.03;
  f.seed = 5;
  const St16Run r = run_st16(port, dev, mport, f, 250);
  EXPECT_EQ(r.counters.requests, 250u);
  EXPECT_EQ(r.mismatched, 0u);
  EXPECT_EQ(r.delivered + r.lost, 250u);
  EXPECT_GT(r.delivered, 220u);
  EXPECT_GT(r.counters.retries, 10u);
  EXPECT_GT(r.counters.naks, 0u);
  EXPECT_GT(r.counters.link.failures(), 5u);
  std::printf("st16 faulty link: %u requests, %u delivered intact, %u reported lost, %u retries, "
              "%u timeouts, %u naks, %u crc, %u runt, %u framing, %u fragment, %u stale\n",
              r.counters.requests, r.delivered, r.lost, r.counters.retries, r.counters.timeouts,
              r.counters.naks, r.counters.link.crc_errors, r.counters.link.runts,
              r.counters.link.framing_errors, r.counters.fragment_errors, r.counters.stale_replies);
}

TEST(St16OverTcp, DisconnectsAreReportedAndTheDriverReconnects) {
  hal::posix::TcpServerPort server;
  ASSERT_EQ(server.listen(0), hal::IoStatus::kOk);
  emu::SceneConfig sc;
  sc.n_stars = 8;
  emu::SceneModel scene(sc);
  emu::St16Device dev(scene);
  dev.latency_us = 1000;
  hal::SerialPortAdapter<hal::posix::TcpServerPort> mport(server);
  hal::posix::TcpClientPort port;
  port.reconnect_interval_us = 20'000;
  ASSERT_EQ(port.open("127.0.0.1", server.port()), hal::IoStatus::kOk);
  emu::FaultConfig f;
  f.disconnect_reply = 0.05;
  f.seed = 9;
  const St16Run r = run_st16(port, dev, mport, f, 150, [&server] { server.drop_client(); });
  EXPECT_EQ(r.mismatched, 0u);
  EXPECT_EQ(r.delivered + r.lost, 150u);
  EXPECT_GT(r.counters.disconnects, 0u);
  EXPECT_GT(port.reconnects(), 0u);
  EXPECT_GT(r.delivered, 100u);
  std::printf("st16 tcp with disconnects: %u requests, %u delivered intact, %u reported lost, "
              "%u disconnects seen, %u reconnects\n", r.counters.requests, r.delivered, r.lost,
              r.counters.disconnects, port.reconnects());
}

TEST(PtyHangUp, DriverSeesADisconnect) {
  PtyMaster master;
  ASSERT_EQ(master.open(), hal::IoStatus::kOk);
  TtyPort port;
  ASSERT_EQ(port.open(master.slave_path(), hal::line_8n1(9600)), hal::IoStatus::kOk);
  std::uint8_t b[8];
  EXPECT_EQ(port.read(b).status, hal::IoStatus::kNoData);
  master.hang_up();
  EXPECT_EQ(port.read(b).status, hal::IoStatus::kDisconnected);
  EXPECT_EQ(port.write(std::span<const std::uint8_t>(b, 1)).status, hal::IoStatus::kDisconnected);
}

}  // namespace
}  // namespace dss
