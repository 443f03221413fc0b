#pragma once
// Transmit queue of the fix link: whole frames in, bytes out as the UART takes them. A frame
// that does not fit is refused whole (never half a frame on the wire) and counted by the caller.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/dss_assert.hpp"
#include "hal/serial_port.hpp"

namespace dss::firmware {

template <std::size_t Capacity>
class TxQueue {
 public:
  bool push(const std::uint8_t* data, std::size_t n) {
    DSS_ASSERT(size_ <= Capacity && head_ < Capacity, size_);
    if (n > Capacity - size_) return false;
    for (std::size_t i = 0; i < n; ++i) buf_[(head_ + size_ + i) % Capacity] = data[i];
    size_ += n;
    return true;
  }

  // Writes what the port takes now (bounded by `max_bytes`); never waits.
  template <hal::SerialPort Port>
  void drain(Port& port, std::size_t max_bytes) {
    while (size_ > 0 && max_bytes > 0) {
      std::size_t run = Capacity - head_ < size_ ? Capacity - head_ : size_;
      if (run > max_bytes) run = max_bytes;
      const hal::IoResult r = port.write(std::span<const std::uint8_t>(buf_.data() + head_, run));
      if (!r.ok() || r.count == 0) return;
      head_ = (head_ + r.count) % Capacity;
      size_ -= r.count;
      max_bytes -= r.count;
    }
  }

  std::size_t size() const { return size_; }
  std::size_t free() const { return Capacity - size_; }
  void clear() { head_ = size_ = 0; }

 private:
  std::array<std::uint8_t, Capacity> buf_{};
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace dss::firmware
