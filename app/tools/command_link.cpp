#include "tools/command_link.hpp"

#include <cstdio>
#include <thread>

#include "protocol/calibration_cov_link.hpp"
#include "protocol/commands.hpp"

namespace dss::tools {

bool Link::send(std::uint8_t id, const std::uint8_t* payload, std::size_t n, std::uint16_t& seq) {
  std::uint8_t wire[protocol::kMaxWireSize];
  seq = seq_++;
  const std::size_t k = protocol::encode_frame(id, seq, payload, n, wire, sizeof wire);
  std::size_t off = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (off < k) {
    const hal::IoResult r = port_.write(std::span<const std::uint8_t>(wire + off, k - off));
    if (r.ok()) off += r.count;
    else if (r.status != hal::IoStatus::kWouldBlock && r.status != hal::IoStatus::kDisconnected) return false;
    if (off < k) {
      if (Clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  return true;
}

bool Link::next(protocol::Frame& out, Clock::time_point deadline) {
  while (Clock::now() < deadline) {
    while (pos_ < len_) {
      if (rx_.push(buf_[pos_++]) == protocol::RxEvent::kFrame) {
        // Copy: the receiver's payload is valid only until its next push.
        const protocol::Frame& f = rx_.frame();
        payload_.assign(f.payload, f.payload + f.payload_size);
        out = f;
        out.payload = payload_.data();
        return true;
      }
    }
    const hal::IoResult r = port_.read(std::span<std::uint8_t>(buf_, sizeof buf_));
    if (r.ok() && r.count > 0) {
      pos_ = 0;
      len_ = r.count;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  return false;
}

std::optional<Reply> command(Link& link, std::uint8_t id, const std::uint8_t* p, std::size_t n,
                             double timeout_s, int attempts, const char* tool) {
  for (int a = 0; a < attempts; ++a) {
    std::uint16_t seq = 0;
    if (!link.send(id, p, n, seq)) return std::nullopt;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
    protocol::Frame f;
    while (link.next(f, deadline)) {
      Reply r;
      if (f.message_id == protocol::kMsgAck && protocol::decode_ack(f.payload, f.payload_size, r.ack_msg) &&
          r.ack_msg.command_id == id && r.ack_msg.command_sequence == seq) {
        r.ack = true;
        return r;
      }
      if (f.message_id == protocol::kMsgNak && protocol::decode_nak(f.payload, f.payload_size, r.nak_msg) &&
          r.nak_msg.command_id == id && r.nak_msg.command_sequence == seq) {
        return r;
      }
    }
    std::fprintf(stderr, "%s: no reply to command 0x%02x (attempt %d of %d)\n", tool, id, a + 1, attempts);
  }
  return std::nullopt;
}

namespace {

// The reply to one GET_SETTINGS (sequence `seq`): SETTINGS, the covariance's two parts, then the
// ACK. A firmware without the covariance sends no parts: it has none.
std::optional<protocol::Settings> settings_reply(Link& link, std::uint16_t seq, Clock::time_point deadline) {
  std::optional<protocol::Settings> record;
  protocol::CovReadback cov;
  protocol::Frame f;
  while (link.next(f, deadline)) {
    protocol::Settings s;
    protocol::AckMessage ack;
    if (f.message_id == protocol::kMsgSettings && protocol::read_settings(f.payload, f.payload_size, s)) {
      record = s;
    } else if (f.message_id == protocol::kMsgCalibrationCov) {
      cov.add(f.payload, f.payload_size);
    } else if (f.message_id == protocol::kMsgAck && protocol::decode_ack(f.payload, f.payload_size, ack) &&
               ack.command_id == protocol::kCmdGetSettings && ack.command_sequence == seq) {
      if (!record) return std::nullopt;
      if (cov.any() && !cov.result(record->calibration_cov)) return std::nullopt;  // a part was lost
      return record;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<protocol::Settings> read_back(Link& link, double timeout_s, int attempts) {
  for (int a = 0; a < attempts; ++a) {
    std::uint16_t seq = 0;
    if (!link.send(protocol::kCmdGetSettings, nullptr, 0, seq)) return std::nullopt;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
    if (auto s = settings_reply(link, seq, deadline)) return s;
  }
  return std::nullopt;
}

}  // namespace dss::tools
