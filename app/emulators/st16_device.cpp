#include "emulators/st16_device.hpp"

namespace dss::emu {

using namespace st16rt;
using namespace st16rt::wire;

void append_result_frames(std::uint8_t dest, std::uint8_t src, bool b_bit,
                          std::span<const std::uint8_t> record, std::vector<std::uint8_t>& out) {
  std::array<std::uint8_t, kMaxEncodedFrame> frame{};
  std::array<std::uint8_t, kFragmentBytes + 1> data{};
  std::size_t at = 0;
  std::uint8_t index = 0;
  do {
    const std::size_t n = std::min(kFragmentBytes, record.size() - at);
    data[0] = index++;
    std::copy(record.begin() + static_cast<std::ptrdiff_t>(at),
              record.begin() + static_cast<std::ptrdiff_t>(at + n), data.begin() + 1);
    at += n;
    const bool last = at >= record.size();
    const auto ctrl = static_cast<std::uint8_t>((last ? kCtrlPollFinal : 0) | (b_bit ? kCtrlB : 0) |
                                                kCtrlAck | static_cast<std::uint8_t>(Command::kReadFile));
    const std::size_t len = nsp_encode(dest, src, ctrl, std::span<const std::uint8_t>(data.data(), n + 1), frame);
    out.insert(out.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(len));
  } while (at < record.size());
}

void St16Device::reply(const NspFrame& cmd, bool ack, std::span<const std::uint8_t> data,
                       std::vector<std::uint8_t>& out, bool final_frame) {
  std::array<std::uint8_t, kMaxEncodedFrame> frame{};
  const auto ctrl = static_cast<std::uint8_t>((final_frame ? kCtrlPollFinal : 0) | (cmd.ctrl & kCtrlB) |
                                              (ack ? kCtrlAck : 0) | cmd.code());
  const std::size_t len = nsp_encode(cmd.src, address_, ctrl, data, frame);
  out.insert(out.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(len));
}

void St16Device::on_byte(std::uint8_t b, std::uint64_t now_us) {
  if (parser_.push(b) != NspEvent::kFrame) return;
  const NspFrame& cmd = parser_.frame();
  if (cmd.dest != address_ || !cmd.poll_final()) return;  // not for us, or not a command
  ++requests;
  if (faults && faults->ignore_request()) return;
  PendingReply r;
  r.due_us = now_us + latency_us;
  if (faults && faults->nak_request()) {
    reply(cmd, false, {}, r.bytes);
  } else {
    switch (static_cast<Command>(cmd.code())) {
      case Command::kPing:
      case Command::kInit:
        reply(cmd, true, {}, r.bytes);
        break;
      case Command::kReadFile:
        if (cmd.data_len == 1 && cmd.data[0] == kResultFileId) {
          const TrackerResult res = scene_.tracker_result(utc_us(now_us, scene_.config().t0_utc_us));
          std::array<std::uint8_t, kMaxResultBytes> rec{};
          const std::size_t n = encode_result(res, rec);
          append_result_frames(cmd.src, address_, cmd.b_bit(), std::span<const std::uint8_t>(rec.data(), n), r.bytes);
          sent_log.push_back(res);
          r.reading = true;
        } else {
          reply(cmd, false, {}, r.bytes);
        }
        break;
      default:
        reply(cmd, false, {}, r.bytes);
        break;
    }
  }
  outbox.push_back(std::move(r));
}

}  // namespace dss::emu
