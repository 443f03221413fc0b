#pragma once
// Polled, non-blocking driver for the Tuff Tilt Digital ("D801") inclinometer. Start-up sequence
// (again after every reconnection): drop stale input, echo off, polled mode (XYC-OFF), output
// format (XDR by default: it has a checksum), a settling gap; then one XY request every period_us.
// poll(now_us) never blocks. A request is answered by the first line that parses as a valid
// reading before its deadline; damaged lines (checksum, format, range), garbage and echoes are
// counted and the wait goes on. A request is retried at most max_retries times (on timeout or an
// ERR reply); after that the reading is reported lost (D801DriverEvent::kLost).
//
// Accounting the tests rely on: counters().requests == readings + lost + (busy() ? 1 : 0).
// The line parser's counters are in counters().line.
#include <array>
#include <cstdint>
#include <span>

#include "common/request_cycle.hpp"
#include "hal/serial_port.hpp"
#include "tufftilt/d801_parser.hpp"

namespace dss::tufftilt {

struct D801Config {
  const char* target = wire::kDefaultTarget;
  const char* source = wire::kDefaultSource;
  D801Format format = D801Format::kXdr;
  bool echo_off = true;
  std::uint64_t period_us = 200'000;
  std::uint64_t timeout_us = 500'000;  // a 60-character line takes 62 ms at 9600, plus averaging
  std::uint8_t max_retries = 2;
  std::uint64_t startup_gap_us = 150'000;
};

struct D801DriverCounters {
  std::uint32_t requests = 0;
  std::uint32_t readings = 0;
  std::uint32_t lost = 0;
  std::uint32_t retries = 0;
  std::uint32_t timeouts = 0;
  std::uint32_t rejected_replies = 0;  // awaited lines that were ERR (ends the attempt) or failed checksum / format / range
  std::uint32_t unsolicited = 0;       // stale readings: none was asked for (late reply, continuous mode)
  std::uint32_t startups = 0;
  std::uint32_t write_errors = 0;
  std::uint32_t read_errors = 0;
  std::uint32_t disconnects = 0;
  D801Counters line{};
};

enum class D801DriverEvent : std::uint8_t { kNone, kReading, kLost };

template <hal::SerialPort Port>
class D801Driver {
 public:
  D801Driver(Port& port, const D801Config& config = {}) : port_(port), cfg_(config) {}

  D801DriverEvent poll(std::uint64_t now_us);

  const D801Reading& reading() const { return reading_; }
  D801DriverCounters counters() const {
    D801DriverCounters c = counters_;
    const drivers::RequestCounters& r = cycle_.counters();
    c.requests = r.requests;
    c.readings = r.delivered;
    c.lost = r.lost;
    c.retries = r.retries;
    c.timeouts = r.timeouts;
    c.line = parser_.counters();
    return c;
  }
  bool busy() const { return cycle_.busy(); }
  bool started() const { return !in_startup_; }
  bool disconnected() const { return disconnected_; }
  const char* last_error_reply() const { return parser_.error_text(); }

 private:
  static constexpr std::size_t kReadChunk = 64;
  static constexpr std::size_t kMaxReadPerPoll = 512;
  static constexpr int kStartupSteps = 3;

  const char* startup_command(int step) const;
  void load(const char* cmd) {
    tx_len_ = format_command(cfg_.target, cfg_.source, cmd, tx_.data(), tx_.size());
    tx_off_ = 0;
  }
  void note_link(hal::IoStatus st);
  drivers::RequestTiming timing() const { return {cfg_.period_us, cfg_.timeout_us, cfg_.max_retries}; }
  void attempt_failed(std::uint64_t now_us);
  void on_event(D801Event e, std::uint64_t now_us);
  void step_startup(std::uint64_t now_us);

  Port& port_;
  D801Config cfg_;
  D801Parser parser_;
  drivers::RequestCycle cycle_;
  bool in_startup_ = true;  // the start-up sequence runs first, and again after a reconnection
  D801DriverEvent event_ = D801DriverEvent::kNone;
  bool disconnected_ = false;
  bool need_startup_ = false;
  int startup_step_ = -1;  // -1: not begun
  std::uint64_t startup_until_us_ = 0;
  std::array<char, wire::kMaxCommand> tx_{};
  std::size_t tx_len_ = 0, tx_off_ = 0;
  D801Reading reading_{};
  D801DriverCounters counters_{};
};

template <hal::SerialPort Port>
const char* D801Driver<Port>::startup_command(int step) const {
  switch (step) {
    case 0: return cfg_.echo_off ? wire::kCmdEchoOff : nullptr;
    case 1: return wire::kCmdPolledMode;
    case 2: return cfg_.format == D801Format::kXdr ? wire::kCmdFormatXdr : wire::kCmdFormatSim;
    default: return nullptr;
  }
}

template <hal::SerialPort Port>
void D801Driver<Port>::note_link(hal::IoStatus st) {
  if (st == hal::IoStatus::kDisconnected) {
    if (!disconnected_) ++counters_.disconnects;
    disconnected_ = true;
  } else if (st == hal::IoStatus::kOk && disconnected_) {
    disconnected_ = false;
    need_startup_ = true;  // the unit may have been power-cycled or swapped
  }
}

template <hal::SerialPort Port>
void D801Driver<Port>::attempt_failed(std::uint64_t now_us) {
  switch (cycle_.fail(now_us, timing())) {
    case drivers::AttemptOutcome::kRetry: tx_off_ = 0; break;  // the same request again
    case drivers::AttemptOutcome::kLost: event_ = D801DriverEvent::kLost; break;
    case drivers::AttemptOutcome::kIgnored: break;
  }
}

template <hal::SerialPort Port>
void D801Driver<Port>::on_event(D801Event e, std::uint64_t now_us) {
  const bool awaiting = cycle_.awaiting();
  switch (e) {
    case D801Event::kReading:
      if (!awaiting) {
        ++counters_.unsolicited;
        return;
      }
      reading_ = parser_.reading();
      cycle_.deliver(now_us, timing());
      event_ = D801DriverEvent::kReading;
      return;
    case D801Event::kErrorReply:  // the unit's own answer to this request: retry at once
      if (awaiting) {
        ++counters_.rejected_replies;
        attempt_failed(now_us);
      }
      return;
    case D801Event::kChecksumError:
    case D801Event::kFormatError:
    case D801Event::kOutOfRange:
      // A damaged or truncated line (noise, a unit reset mid-line) is not the unit's answer: the
      // intact reply may follow, so the wait goes on until the deadline.
      if (awaiting) ++counters_.rejected_replies;
      return;
    default:  // echo, garbage, overlong, nothing: counted by the parser; the reply may still come
      return;
  }
}

template <hal::SerialPort Port>
void D801Driver<Port>::step_startup(std::uint64_t now_us) {
  if (startup_step_ < 0) {
    ++counters_.startups;
    port_.discard_input();
    startup_step_ = 0;
    tx_len_ = 0;
  }
  while (startup_step_ < kStartupSteps) {
    if (tx_len_ == 0) {
      const char* cmd = startup_command(startup_step_);
      if (cmd == nullptr) {
        ++startup_step_;
        continue;
      }
      load(cmd);
    }
    const hal::IoStatus st = hal::write_pending(
        port_, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(tx_.data()), tx_len_), tx_off_);
    note_link(st);
    if (st != hal::IoStatus::kOk) {
      if (st != hal::IoStatus::kWouldBlock && st != hal::IoStatus::kDisconnected) ++counters_.write_errors;
      return;  // try again on the next poll
    }
    tx_len_ = 0;
    ++startup_step_;
    startup_until_us_ = now_us + cfg_.startup_gap_us;
  }
  if (now_us >= startup_until_us_) {
    in_startup_ = false;
    startup_step_ = -1;
    cycle_.schedule_now(now_us);
  }
}

template <hal::SerialPort Port>
D801DriverEvent D801Driver<Port>::poll(std::uint64_t now_us) {
  event_ = D801DriverEvent::kNone;
  std::array<std::uint8_t, kReadChunk> chunk{};
  for (std::size_t total = 0; total < kMaxReadPerPoll;) {
    const hal::IoResult r = port_.read(chunk);
    note_link(r.status);
    if (r.status == hal::IoStatus::kError) ++counters_.read_errors;
    if (!r.ok() || r.count == 0) break;
    total += r.count;
    for (std::size_t i = 0; i < r.count; ++i) {
      const D801Event e = parser_.push(chunk[i]);
      if (e != D801Event::kNone) on_event(e, now_us);
    }
  }
  if (cycle_.awaiting() && cycle_.time_out(now_us)) attempt_failed(now_us);
  if (cycle_.idle() && need_startup_) {  // also mid-start-up: the unit may have lost what it got
    need_startup_ = false;
    in_startup_ = true;
    startup_step_ = -1;  // from the first command again
  }
  if (in_startup_) {
    step_startup(now_us);
    if (in_startup_) return event_;
  }
  if (event_ == D801DriverEvent::kNone && cycle_.start_if_due(now_us, timing())) load(wire::kCmdRead);
  if (cycle_.sending()) {
    const hal::IoStatus st = hal::write_pending(
        port_, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(tx_.data()), tx_len_), tx_off_);
    note_link(st);
    if (st == hal::IoStatus::kOk) {
      cycle_.sent();
    } else if (st != hal::IoStatus::kWouldBlock && st != hal::IoStatus::kDisconnected) {
      ++counters_.write_errors;
    }
    if (cycle_.sending() && cycle_.time_out(now_us)) attempt_failed(now_us);
  }
  return event_;
}

}  // namespace dss::tufftilt
