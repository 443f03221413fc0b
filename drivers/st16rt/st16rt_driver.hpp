#pragma once
// Polled, non-blocking ST-16RT driver: asks the tracker for its latest result every period_us
// (READ FILE of the result file, st16rt_wire.hpp), reassembles the multi-frame reply, decodes it
// and hands it out. poll(now_us) never blocks: it reads what has arrived, writes what fits and
// returns. Each request is retried at most max_retries times (on timeout, NAK, a missing fragment
// or a bad result); after that the reading is reported lost (St16Event::kLost).
//
// Accounting the tests rely on: counters().requests == results + lost + (busy() ? 1 : 0).
// Every failure has its own counter; the deframer's are in counters().link.
#include <array>
#include <cstdint>
#include <span>

#include "common/request_cycle.hpp"
#include "core/dss_assert.hpp"
#include "hal/serial_port.hpp"
#include "st16rt/nsp_parser.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::st16rt {

struct St16Config {
  std::uint8_t host_address = wire::kDefaultHostAddress;
  std::uint8_t tracker_address = wire::kDefaultTrackerAddress;
  std::uint64_t period_us = 500'000;   // 2 Hz, the tracker's rate
  std::uint64_t timeout_us = 300'000;  // per attempt: a 64-star reply is ~120 ms at 115200
  std::uint8_t max_retries = 2;
};

struct St16Counters {
  std::uint32_t requests = 0;       // readings asked for
  std::uint32_t results = 0;        // readings delivered intact
  std::uint32_t lost = 0;           // readings given up after the retries
  std::uint32_t retries = 0;
  std::uint32_t timeouts = 0;
  std::uint32_t naks = 0;
  std::uint32_t stale_replies = 0;  // a reply to an older request (B bit or code mismatch), or none asked
  std::uint32_t misaddressed = 0;   // frame not from the tracker to us
  std::uint32_t fragment_errors = 0;
  std::uint32_t bad_results = 0;    // CRC-clean but failing decode_result()
  std::uint32_t write_errors = 0;
  std::uint32_t read_errors = 0;
  std::uint32_t disconnects = 0;
  ResultError last_result_error = ResultError::kOk;
  NspCounters link{};
};

enum class St16Event : std::uint8_t { kNone, kResult, kLost };

template <hal::SerialPort Port>
class St16Driver {
 public:
  St16Driver(Port& port, const St16Config& config = {}) : port_(port), cfg_(config) {}

  St16Event poll(std::uint64_t now_us);

  // The last delivered result (valid after a kResult event).
  const TrackerResult& result() const { return result_; }
  St16Counters counters() const {
    St16Counters c = counters_;
    const drivers::RequestCounters& r = cycle_.counters();
    c.requests = r.requests;
    c.results = r.delivered;
    c.lost = r.lost;
    c.retries = r.retries;
    c.timeouts = r.timeouts;
    c.link = parser_.counters();
    return c;
  }
  bool busy() const { return cycle_.busy(); }
  bool disconnected() const { return disconnected_; }

 private:
  static constexpr std::size_t kReadChunk = 64;
  static constexpr std::size_t kMaxReadPerPoll = 1024;  // bounds the work of one poll()

  drivers::RequestTiming timing() const { return {cfg_.period_us, cfg_.timeout_us, cfg_.max_retries}; }
  void load_request();
  void restart_reassembly();
  void attempt_failed(std::uint64_t now_us);
  void on_frame(const NspFrame& f, std::uint64_t now_us);

  Port& port_;
  St16Config cfg_;
  NspParser parser_;
  drivers::RequestCycle cycle_;
  St16Event event_ = St16Event::kNone;
  bool b_bit_ = false;
  bool disconnected_ = false;
  std::array<std::uint8_t, wire::kMaxEncodedFrame> tx_{};
  std::size_t tx_len_ = 0, tx_off_ = 0;
  std::array<std::uint8_t, wire::kMaxResultBytes> rx_result_{};
  std::size_t rx_result_len_ = 0;
  std::uint8_t next_fragment_ = 0;
  bool resyncing_ = false;
  TrackerResult result_{};
  St16Counters counters_{};
};

// A new request: READ FILE of the result file, with the B bit toggled so that its reply can be
// told from a late reply to the previous request.
template <hal::SerialPort Port>
void St16Driver<Port>::load_request() {
  b_bit_ = !b_bit_;
  const std::uint8_t ctrl = static_cast<std::uint8_t>(
      wire::kCtrlPollFinal | (b_bit_ ? wire::kCtrlB : 0) |
      static_cast<std::uint8_t>(wire::Command::kReadFile));
  const std::uint8_t data[1] = {wire::kResultFileId};
  tx_len_ = nsp_encode(cfg_.tracker_address, cfg_.host_address, ctrl, data, tx_);
  tx_off_ = 0;
  restart_reassembly();
}

template <hal::SerialPort Port>
void St16Driver<Port>::restart_reassembly() {
  rx_result_len_ = 0;
  next_fragment_ = 0;
  resyncing_ = false;
}

template <hal::SerialPort Port>
void St16Driver<Port>::attempt_failed(std::uint64_t now_us) {
  switch (cycle_.fail(now_us, timing())) {
    case drivers::AttemptOutcome::kRetry:
      tx_off_ = 0;  // same frame, same B bit
      restart_reassembly();
      break;
    case drivers::AttemptOutcome::kLost: event_ = St16Event::kLost; break;
    case drivers::AttemptOutcome::kIgnored: break;
  }
}

template <hal::SerialPort Port>
void St16Driver<Port>::on_frame(const NspFrame& f, std::uint64_t now_us) {
  if (f.dest != cfg_.host_address || f.src != cfg_.tracker_address) {
    ++counters_.misaddressed;
    return;
  }
  if (!cycle_.awaiting() || f.code() != static_cast<std::uint8_t>(wire::Command::kReadFile) ||
      f.b_bit() != b_bit_) {
    ++counters_.stale_replies;
    return;
  }
  if (!f.ack()) {
    ++counters_.naks;
    attempt_failed(now_us);
    return;
  }
  const auto data = f.payload();
  const bool fits = !data.empty() && data.size() - 1 <= rx_result_.size() - rx_result_len_;
  if (fits && data[0] == 0 && next_fragment_ != 0) {
    // A new reply starts over an unfinished one (its fragments were lost): begin again.
    ++counters_.fragment_errors;
    rx_result_len_ = 0;
    next_fragment_ = 0;
  }
  if (!fits || data[0] != next_fragment_) {
    // A fragment is missing. More fragments of this reply may still be on the wire: retrying now
    // would mistake them for the retry's reply, so wait for the reply's final frame (or the
    // timeout) and retry then.
    if (!resyncing_) ++counters_.fragment_errors;
    resyncing_ = true;
    rx_result_len_ = 0;
    next_fragment_ = 0;
    if (f.poll_final()) {
      resyncing_ = false;
      attempt_failed(now_us);
    }
    return;
  }
  resyncing_ = false;
  DSS_ASSERT(rx_result_len_ + data.size() - 1 <= rx_result_.size(), rx_result_len_);  // `fits` above
  for (std::size_t i = 1; i < data.size(); ++i) rx_result_[rx_result_len_++] = data[i];
  ++next_fragment_;
  if (!f.poll_final()) return;
  const ResultError e = decode_result(std::span<const std::uint8_t>(rx_result_.data(), rx_result_len_), result_);
  if (e != ResultError::kOk) {
    ++counters_.bad_results;
    counters_.last_result_error = e;
    attempt_failed(now_us);
    return;
  }
  cycle_.deliver(now_us, timing());
  event_ = St16Event::kResult;
}

template <hal::SerialPort Port>
St16Event St16Driver<Port>::poll(std::uint64_t now_us) {
  event_ = St16Event::kNone;
  // Receive what is there.
  std::array<std::uint8_t, kReadChunk> chunk{};
  for (std::size_t total = 0; total < kMaxReadPerPoll;) {
    const hal::IoResult r = port_.read(chunk);
    if (r.status == hal::IoStatus::kDisconnected) {
      if (!disconnected_) ++counters_.disconnects;
      disconnected_ = true;
      break;
    }
    if (r.status == hal::IoStatus::kError) {
      ++counters_.read_errors;
      break;
    }
    if (!r.ok() || r.count == 0) break;
    disconnected_ = false;
    total += r.count;
    for (std::size_t i = 0; i < r.count; ++i)
      if (parser_.push(chunk[i]) == NspEvent::kFrame) on_frame(parser_.frame(), now_us);
  }
  // Time-outs and requests.
  if (cycle_.awaiting() && cycle_.time_out(now_us)) attempt_failed(now_us);
  if (event_ == St16Event::kNone && cycle_.start_if_due(now_us, timing())) load_request();
  if (cycle_.sending()) {
    const hal::IoStatus st = hal::write_pending(port_, std::span<const std::uint8_t>(tx_.data(), tx_len_), tx_off_);
    if (st == hal::IoStatus::kOk) {
      cycle_.sent();
    } else if (st == hal::IoStatus::kDisconnected) {
      if (!disconnected_) ++counters_.disconnects;
      disconnected_ = true;
    } else if (st != hal::IoStatus::kWouldBlock) {
      ++counters_.write_errors;
    }
    if (cycle_.sending() && cycle_.time_out(now_us)) attempt_failed(now_us);
  }
  return event_;
}

}  // namespace dss::st16rt
