#pragma once
// A serial port that lets at most one byte through per gap_us of a clock (`dss hil
// --qemu-record`, docs/hil.md). In QEMU's record mode every byte QEMU reads from a chardev
// becomes a recorded event, and the events are handed to the UART only when the vCPU next stops
// to account time; QEMU's main loop reads the socket byte after byte meanwhile (the UART still
// looks empty), so a burst reaches the CMSDK UART's one-byte receive register all at once and
// all but its last byte are overrun. Written one by one, gap_us of QEMU's clock apart, each byte
// is delivered before the next one arrives. Writes are queued here (never refused); pump() moves
// the next due byte on.
#include <cstdint>
#include <deque>
#include <span>

#include "hal/serial_port.hpp"

namespace dss::tools {

class PacedPort final : public hal::ISerialPort {
 public:
  PacedPort(hal::ISerialPort& inner, std::uint64_t gap_us) : inner_(inner), gap_us_(gap_us) {}

  hal::IoResult read(std::span<std::uint8_t> rx) override { return inner_.read(rx); }
  hal::IoResult write(std::span<const std::uint8_t> tx) override {
    queue_.insert(queue_.end(), tx.begin(), tx.end());
    return {hal::IoStatus::kOk, tx.size()};
  }
  hal::IoStatus configure(const hal::LineSettings& settings) override { return inner_.configure(settings); }
  void discard_input() override { inner_.discard_input(); }

  // Sends the next queued byte when gap_us has passed since the previous one.
  void pump(std::uint64_t now_us) {
    if (queue_.empty() || now_us < next_us_) return;
    const std::uint8_t b = queue_.front();
    if (inner_.write(std::span<const std::uint8_t>(&b, 1)).count != 1) return;
    queue_.pop_front();
    next_us_ = now_us + gap_us_;
  }
  // A hang-up loses what was still on the way.
  void clear() { queue_.clear(); }
  std::size_t queued() const { return queue_.size(); }

 private:
  hal::ISerialPort& inner_;
  std::uint64_t gap_us_;
  std::uint64_t next_us_ = 0;
  std::deque<std::uint8_t> queue_;
};

}  // namespace dss::tools
