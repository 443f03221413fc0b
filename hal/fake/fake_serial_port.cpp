#include "hal/fake/fake_serial_port.hpp"

#include <algorithm>
#include <cstring>

namespace dss::hal::fake {

IoResult FakeSerialPort::read(std::span<std::uint8_t> rx) {
  IoResult r{IoStatus::kNoData, 0};
  if (disconnected_) {
    r.status = IoStatus::kDisconnected;
  } else if (read_faults_left_ > 0) {
    --read_faults_left_;
    r.status = read_fault_;
  } else {
    const std::size_t n = std::min({rx.size(), rx_.size(), max_read_chunk});
    for (std::size_t i = 0; i < n; ++i) {
      rx[i] = rx_.front();
      rx_.pop_front();
    }
    if (n > 0) r = {IoStatus::kOk, n};
  }
  calls_.push_back({SerialOp::kRead, rx.size(), r});
  return r;
}

IoResult FakeSerialPort::write(std::span<const std::uint8_t> tx) {
  IoResult r{IoStatus::kOk, 0};
  if (disconnected_) {
    r.status = IoStatus::kDisconnected;
  } else if (write_faults_left_ > 0) {
    --write_faults_left_;
    r.status = write_fault_;
  } else {
    const std::size_t n = std::min(tx.size(), tx_capacity);
    if (n == 0 && !tx.empty()) {
      r.status = IoStatus::kWouldBlock;
    } else {
      tx_.insert(tx_.end(), tx.begin(), tx.begin() + static_cast<std::ptrdiff_t>(n));
      r.count = n;
    }
  }
  calls_.push_back({SerialOp::kWrite, tx.size(), r});
  if (r.ok() && r.count > 0 && responder) responder(tx.first(r.count));
  return r;
}

IoStatus FakeSerialPort::configure(const LineSettings& s) {
  const IoStatus st = disconnected_ ? IoStatus::kDisconnected : configure_result;
  if (st == IoStatus::kOk) settings_ = s;
  calls_.push_back({SerialOp::kConfigure, 0, {st, 0}});
  return st;
}

void FakeSerialPort::discard_input() {
  rx_.clear();
  calls_.push_back({SerialOp::kDiscardInput, 0, {IoStatus::kOk, 0}});
}

void FakeSerialPort::push_rx(std::span<const std::uint8_t> bytes) {
  rx_.insert(rx_.end(), bytes.begin(), bytes.end());
}

void FakeSerialPort::push_rx(const char* text) {
  push_rx(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text),
                                        std::strlen(text)));
}

std::vector<std::uint8_t> FakeSerialPort::take_tx() {
  std::vector<std::uint8_t> out;
  out.swap(tx_);
  return out;
}

std::size_t FakeSerialPort::count(SerialOp op) const {
  return static_cast<std::size_t>(
      std::count_if(calls_.begin(), calls_.end(), [op](const SerialCall& c) { return c.op == op; }));
}

}  // namespace dss::hal::fake
