#pragma once
// The firmware's command link from the host (app/protocol/PROTOCOL.md): frames out, checked
// frames in, a command with its ACK or NAK (matched by id and sequence, with retries), and the
// settings read back (GET_SETTINGS). Used by the commands that change the firmware's settings.
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "hal/serial_port.hpp"
#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"

namespace dss::tools {

using Clock = std::chrono::steady_clock;

class Link {
 public:
  explicit Link(hal::ISerialPort& port) : port_(port) {}
  bool send(std::uint8_t id, const std::uint8_t* payload, std::size_t n, std::uint16_t& seq);
  // Waits for the next checked frame until `deadline`; false on timeout.
  bool next(protocol::Frame& out, Clock::time_point deadline);

 private:
  hal::ISerialPort& port_;
  std::uint16_t seq_ = 0x4000;
  protocol::FrameReceiver rx_;
  std::uint8_t buf_[512];
  std::size_t pos_ = 0, len_ = 0;
  std::vector<std::uint8_t> payload_;
};

struct Reply {
  bool ack = false;
  protocol::AckMessage ack_msg;
  protocol::NakMessage nak_msg;
};

// Sends a command and waits for its ACK or NAK; a missing reply is reported on stderr as `tool`.
std::optional<Reply> command(Link& link, std::uint8_t id, const std::uint8_t* p, std::size_t n,
                             double timeout_s, int attempts, const char* tool);

// GET_SETTINGS and its reply: the settings in use, the calibration covariance included (nullopt
// when no complete reply came in `attempts` tries).
std::optional<protocol::Settings> read_back(Link& link, double timeout_s, int attempts);

}  // namespace dss::tools
