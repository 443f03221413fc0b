#pragma once
// In-memory, scriptable serial port for unit tests (host only; heap allowed here). It satisfies
// hal::SerialPort and also records every call, in the style of F Prime test stubs, so a test can
// assert on what the driver did (how many reads, which line settings, partial writes).
//
// Scripting:
//  - push_rx(bytes): bytes the "device" sends; read() hands them out (max_read_chunk at a time).
//  - tx(): everything the driver wrote; take_tx() returns and clears it.
//  - responder: called after every accepted write with the bytes just written; a test or an
//    in-process emulator pushes its reply from there.
//  - Faults: fail_reads(status, n) / fail_writes(status, n) make the next n calls fail with
//    `status`; set_disconnected(true) makes every call report kDisconnected until cleared;
//    tx_capacity limits the bytes one write() takes (0: kWouldBlock); configure_result makes
//    configure() fail.
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "hal/clock.hpp"
#include "hal/serial_port.hpp"

namespace dss::hal::fake {

enum class SerialOp : std::uint8_t { kRead, kWrite, kConfigure, kDiscardInput };

struct SerialCall {
  SerialOp op;
  std::size_t requested;  // buffer size for read/write, 0 otherwise
  IoResult result;        // status and count (configure: status only)
};

class FakeSerialPort {
 public:
  // hal::SerialPort
  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  IoStatus configure(const LineSettings& settings);
  void discard_input();

  // Script the device side.
  void push_rx(std::span<const std::uint8_t> bytes);
  void push_rx(const char* text);
  std::size_t rx_pending() const { return rx_.size(); }
  const std::vector<std::uint8_t>& tx() const { return tx_; }
  std::vector<std::uint8_t> take_tx();
  std::function<void(std::span<const std::uint8_t>)> responder;

  // Faults.
  void fail_reads(IoStatus status, int n) { read_fault_ = status, read_faults_left_ = n; }
  void fail_writes(IoStatus status, int n) { write_fault_ = status, write_faults_left_ = n; }
  void set_disconnected(bool d) { disconnected_ = d; }
  std::size_t max_read_chunk = SIZE_MAX;
  std::size_t tx_capacity = SIZE_MAX;
  IoStatus configure_result = IoStatus::kOk;

  // Recording.
  const std::vector<SerialCall>& calls() const { return calls_; }
  std::size_t count(SerialOp op) const;
  const LineSettings& settings() const { return settings_; }
  void clear_calls() { calls_.clear(); }

 private:
  std::deque<std::uint8_t> rx_;
  std::vector<std::uint8_t> tx_;
  std::vector<SerialCall> calls_;
  LineSettings settings_{};
  IoStatus read_fault_ = IoStatus::kOk, write_fault_ = IoStatus::kOk;
  int read_faults_left_ = 0, write_faults_left_ = 0;
  bool disconnected_ = false;
};
static_assert(SerialPort<FakeSerialPort>);

// A clock the test moves by hand.
class FakeClock {
 public:
  std::uint64_t now_us() const { return now_us_; }
  void set_us(std::uint64_t t) { now_us_ = t; }
  void advance_us(std::uint64_t dt) { now_us_ += dt; }

 private:
  std::uint64_t now_us_ = 0;
};
static_assert(MonotonicClock<FakeClock>);

}  // namespace dss::hal::fake
